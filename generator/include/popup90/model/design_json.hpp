// The design file (*.popup.json, SPEC §2): a strict reader (every error names the file and the
// JSON path) and the canonical writer the edit commands rewrite it with.
#pragma once
#include <string>

#include "popup90/model/design.hpp"

namespace popup90 {

// Reads and validates a *.popup.json file; throws popup90::Error naming the file and JSON path.
Design load_design(const std::string& path);
Design parse_design(const std::string& json_text, const std::string& source_name);
// Canonical JSON text of a design (stable key order and number formatting).
std::string design_to_json(const Design& d);

}  // namespace popup90
