// Fuzz target: an OFF file as a design's target -> load_target (CGAL's reader, closedness and
// self-intersection checks, repairs, placement).
#include "fuzz_util.hpp"
#include "popup90/base/error.hpp"
#include "popup90/model/target_mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = popup90::fuzz::write_temp(data, size, ".off");
  popup90::Design d;
  d.name = "fuzz";
  d.source_path = "/tmp/fuzz.popup.json";
  d.base = {100, 70, 50};
  popup90::Target t;
  t.file = path;
  d.target = t;
  try {
    popup90::load_target(d);
  } catch (const popup90::Error&) {}
  return 0;
}
