// Fuzz target: STL bytes (binary or ASCII) -> read_stl -> the checks every output passes.
#include "fuzz_util.hpp"
#include "popup90/base/error.hpp"
#include "popup90/geom/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = popup90::fuzz::write_temp(data, size, ".stl");
  try {
    const popup90::Mesh m = popup90::read_stl(path);
    popup90::analyze(m);
    popup90::analyze(popup90::as_stored(m));
  } catch (const popup90::Error&) {}
  return 0;
}
