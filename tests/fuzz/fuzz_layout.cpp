// Fuzz target: the prototype's LAYOUT.txt -> import_prototype_layout.
#include "fuzz_util.hpp"
#include "popup90/base/error.hpp"
#include "popup90/model/prototype_layout.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = popup90::fuzz::write_temp(data, size, ".txt");
  try {
    std::vector<std::string> warnings;
    popup90::import_prototype_layout(path, {100, 73.5, 44.75}, 10, &warnings);
  } catch (const popup90::Error&) {}
  return 0;
}
