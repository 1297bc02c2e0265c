// Fuzz target: a profiles file and a parameter sets file (the Customizer's NAME.json) ->
// load_profiles and parameter_sets_text. Any input must end in profiles, a text, or an Error.
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "popup90/base/error.hpp"
#include "popup90/model/profiles.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    popup90::load_profiles(popup90::fuzz::write_temp(data, size, ".json"));
  } catch (const popup90::Error&) {}
  try {
    popup90::parameter_sets_text(text, "fuzz.json", {{"design", {{"T", 2.0}}}}, {"T"}, false);
  } catch (const popup90::Error&) {}
  return 0;
}
