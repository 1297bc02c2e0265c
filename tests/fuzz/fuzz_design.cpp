// Fuzz target: *.popup.json text -> parse_design -> kinematics -> constraints. Any input must end
// in a design or an Error, never a crash, hang or sanitizer report.
#include <cstdint>
#include <string>

#include "popup90/base/error.hpp"
#include "popup90/model/constraints.hpp"
#include "popup90/model/design.hpp"
#include "popup90/model/design_json.hpp"
#include "popup90/model/kinematics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const popup90::Design d =
        popup90::parse_design(std::string(reinterpret_cast<const char*>(data), size), "fuzz.popup.json");
    if (d.components.size() > 64) return 0;  // the checks are quadratic; large designs are the limits test's business
    const popup90::Kinematics k(d);
    popup90::check_constraints(d, k);
  } catch (const popup90::Error&) {}
  return 0;
}
