// Strict JSON for the files people write and edit (designs, profiles, parameter sets): duplicate
// keys are errors (nlohmann keeps the last one silently), and nesting depth, string sizes and
// chosen arrays are bounded while parsing, so a hostile file costs neither the stack nor minutes.
// Parsing is linear (a SAX handler over nlohmann's DOM builder; its callback parser is quadratic
// in arrays of objects). Values go into messages only through describe_json / quote_text
// (error.hpp): short, with control characters (a NUL, a newline) escaped.
#pragma once
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "popup90/base/error.hpp"

namespace popup90 {

struct JsonLimits {
  size_t depth = 32;     // nested arrays and objects
  size_t string = 4096;  // bytes of one string or key
  struct Array {
    size_t max;
    std::string what;  // "components": the error says "more than 1000 components"
  };
  std::map<std::string, Array> arrays;  // by path, e.g. "components"
};

// Parses `text`; Error "FILE:LINE:COL: invalid JSON: ..." or "FILE: PATH: ..." naming the place.
nlohmann::json parse_json_strict(const std::string& text, const std::string& file, const JsonLimits& limits = {});

// A key in a JSON path of a message: as it is when it is a plain name (letters, digits, '_', '-'),
// else quoted with control characters escaped.
std::string json_path_key(const std::string& k);
// A value for a message, never long: 12.5, true, "abc" (quoted, cut at 40 characters),
// "an array of 3 values", "an object of 2 keys".
std::string describe_json(const nlohmann::json& j);

}  // namespace popup90
