// One error type for bad input: the message already names the file / JSON path / component.
#pragma once
#include <stdexcept>
#include <string>

namespace popup90 {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Formats a length for messages: at most 3 decimals, always at least one ("2.0", "1.455").
std::string fmt_len(double v);
// The same without a trailing ".0", as a maker writes lengths: "30.4", "10", "0.25".
std::string fmt_short(double v);
// Text from a file or the command line, for a message: "\"text\"" with control characters
// escaped (\n, \u0000: a NUL would cut the message short) and beyond `max` bytes cut ("...").
std::string quote_text(const std::string& s, size_t max = 40);
// The shortest decimal that reads back as exactly v ("0.1", "2", "0.0625"): for files.
std::string fmt_exact(double v);

}  // namespace popup90
