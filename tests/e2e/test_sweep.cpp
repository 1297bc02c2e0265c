// Never an unprintable print from a valid design (issue 15, item 3): every target design popup90
// ships, the authors' bunny layout and the README tutorial's bunny, decided and rendered natively
// at every g_f in {0.2, ..., 0.7} and T in {1.6, 1.8, 2.0} where the constraints hold (what
// `popup90 verify D -D T=.. -D g_f=..` does), fold from 180 to 90 degrees without a collision and
// print: one closed manifold piece, hinges T_f webs at least a nozzle long, no strip or bridge
// narrower than the nozzle. So does the bunny sunk 0 to 3 mm into the floor.
#include <doctest/doctest.h>

#include "checks.hpp"
#include "popup90/base/error.hpp"
#include "popup90/model/design_json.hpp"

using namespace popup90;
using namespace popup90::test;
namespace fs = std::filesystem;

namespace {

// Decides, renders and verifies `design` at `overrides`; false when a constraint refuses them.
bool verified(const std::string& design, const std::map<std::string, double>& overrides, const std::string& what) {
  Prepared p = prepare(design, overrides, nullptr, Upto::checks);
  if (!p.violations.empty()) {
    MESSAGE(what << ": refused by the constraints (" << p.violations[0].message << ")");
    return false;
  }
  build(p);
  const Verification v = verify(p);
  CAPTURE(what);
  for (const FoldContact& c : v.fold.interferences)
    FAIL_CHECK(c.a << " and " << c.b << (c.crossing ? " cross" : " touch") << " at " << c.theta << " degrees");
  for (const std::string& problem : v.print.problems) FAIL_CHECK(problem);
  return true;
}

void sweep(const std::string& design) {
  int built = 0, points = 0;
  for (const double T : {1.6, 1.8, 2.0})
    for (const double g_f : {0.2, 0.3, 0.4, 0.5, 0.6, 0.7}) {
      ++points;
      built += verified(design, {{"T", T}, {"g_f", g_f}}, "T = " + fmt_len(T) + ", g_f = " + fmt_len(g_f));
    }
  MESSAGE(design << ": " << built << " of " << points << " (T, g_f) pairs hold the constraints; each verified");
  // Every pair holds on the designs swept today; a design change that loses most of them
  // would make this test vacuous.
  CHECK(built >= points * 2 / 3);
}

}  // namespace

TEST_CASE("sweep: the bunny at every T and g_f") { sweep(example("bunny")); }
TEST_CASE("sweep: the torus at every T and g_f") { sweep(example("torus")); }
TEST_CASE("sweep: the double torus at every T and g_f") { sweep(example("double-torus")); }
TEST_CASE("sweep: the tower at every T and g_f") { sweep(example("tower")); }

TEST_CASE("sweep: the authors' bunny layout at every T and g_f") {
  const std::string design = reference_bunny("sweep_reference");
  if (design.empty()) {
    MESSAGE("SKIPPED: the prototype's reference data is not at " << POPUP90_SHARED_DIR << "/data/reference");
    return;
  }
  sweep(design);
}

TEST_CASE("sweep: the README tutorial's bunny at every T and g_f") {
  // The tutorial's edits, up to the first command that only looks at the design.
  std::string script = tutorial_script();
  const auto look = script.find("\npopup90 list");
  REQUIRE(look != std::string::npos);
  script.resize(look + 1);
  const fs::path dir = scratch("sweep_tutorial");
  write_file_atomic((dir / "edits.sh").string(), "set -euo pipefail\ncd " + dir.string() + "\n" + script);
  const Cmd c = run("bash " + (dir / "edits.sh").string());
  INFO(c.out);
  REQUIRE(c.rc == 0);
  sweep((dir / "my-bunny/bunny.popup.json").string());
}

TEST_CASE("sweep: the bunny sunk 0 to 3 mm into the floor") {
  Design d = load_design(example("bunny"));
  TargetInfo info;
  load_target(d, &info);
  const double bottom = info.bbox.min.z;
  d.target->file = (fs::path(POPUP90_SOURCE_DIR) / "examples/bunny" / d.target->file).string();
  fs::create_directories("sweep_sunk");
  for (const double depth : {0.0, 1.0, 2.0, 3.0}) {
    Design s = d;
    s.target->translate[2] += -depth - bottom;
    const std::string path = fs::absolute("sweep_sunk/sunk" + fmt_len(depth) + ".popup.json").string();
    write_file_atomic(path, design_to_json(s));
    TargetInfo placed;
    load_target(load_design(path), &placed);
    REQUIRE(placed.bbox.min.z == doctest::Approx(-depth).epsilon(1e-5));
    CHECK(verified(path, {}, "sunk " + fmt_len(depth) + " mm"));
  }
}
