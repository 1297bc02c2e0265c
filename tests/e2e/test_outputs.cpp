// What a maker gets beside the STL: the 3MF, the fabrication report, and G-code from PrusaSlicer
// (sliced with the repository's TPU settings) without errors or mesh repairs.
#include <nlohmann/json.hpp>

#include "checks.hpp"
#include "popup90/products/slicer.hpp"

using namespace popup90;
using namespace popup90::test;
namespace fs = std::filesystem;

namespace {

struct Rendered {
  fs::path dir;
  Cmd cmd;
};

Rendered render_example(const std::string& ex, const std::string& extra) {
  const fs::path dir = fs::absolute("outputs_" + ex);
  fs::remove_all(dir);
  const Cmd c = run(std::string(POPUP90_BIN) + " render " + example(ex) + " --engine native -q -o " +
                    (dir / (ex + ".stl")).string() + " " + extra);
  return {dir, c};
}

double info_value(const std::string& info, const std::string& key) {
  const auto at = info.find(key + " = ");
  return at == std::string::npos ? -1 : std::stod(info.substr(at + key.size() + 3));
}

}  // namespace

TEST_CASE("outputs: every example slices with PrusaSlicer into G-code, no errors or repairs; 3MF equals the STL") {
  const std::string slicer = find_prusa_slicer();
  REQUIRE_MESSAGE(!slicer.empty(), "prusa-slicer is not installed: scripts/setup.sh installs it");
  for (const char* ex : {"single", "siblings", "tree", "bunny", "torus", "double-torus", "tower"}) {
    CAPTURE(ex);
    const Rendered r = render_example(ex, "--slice");
    INFO(r.cmd.out);
    REQUIRE(r.cmd.rc == 0);
    CHECK(r.cmd.out.find("prusa-slicer:") == std::string::npos);  // no complaint passed on
    const std::string gcode = read_text_file((r.dir / (std::string(ex) + ".gcode")).string());
    CHECK(gcode.size() > 10000);
    CHECK(gcode.find("; estimated printing time (normal mode) = ") != std::string::npos);
    CHECK(gcode.find("G1 ") != std::string::npos);
    // The slicer reads both outputs as the same closed solid.
    const Cmd stl = run(slicer + " --info " + (r.dir / (std::string(ex) + ".stl")).string());
    const Cmd mf = run(slicer + " --info " + (r.dir / (std::string(ex) + ".3mf")).string());
    CHECK(stl.out.find("manifold = yes") != std::string::npos);
    CHECK(mf.out.find("manifold = yes") != std::string::npos);
    CHECK(info_value(mf.out, "number_of_parts") == 1);
    const double v = analyze(read_stl((r.dir / (std::string(ex) + ".stl")).string())).volume;
    CHECK(info_value(stl.out, "volume") == doctest::Approx(v).epsilon(1e-4));
    CHECK(info_value(mf.out, "volume") == doctest::Approx(v).epsilon(1e-4));
    const auto rep = nlohmann::json::parse(read_text_file((r.dir / (std::string(ex) + ".report.json")).string()));
    CHECK(rep["slicer"]["filament_g"].get<double>() > 0);
    CHECK(!rep["slicer"]["time"].get<std::string>().empty());
  }
}

TEST_CASE("outputs: the report of a planar design: rectangles, hinge lengths, overhangs are the hinge gaps") {
  const Rendered r = render_example("single", "--verify");
  INFO(r.cmd.out);
  REQUIRE(r.cmd.rc == 0);
  const auto rep = nlohmann::json::parse(read_text_file((r.dir / "single.report.json").string()));
  const Prepared p = prepare(example("single"));
  const PrintParams& pp = p.design.print;
  const ComponentGeometry& c = p.kin.component(1);
  REQUIRE(rep["patches"].size() == 4);
  for (const auto& pa : rep["patches"]) CHECK(pa["shape"] == "rectangle");
  // Component 1 (x 20..60) cuts the base fold: 80 − (40 + 2 g) of it is left; its own hinges are whole.
  CHECK(rep["patches"][0]["hinge_concave_mm"].get<double>() == doctest::Approx(80 - (40 + 2 * pp.g)));
  CHECK(rep["patches"][2]["hinge_concave_mm"].get<double>() == doctest::Approx(c.x1 - c.x0));
  CHECK(rep["patches"][2]["hinge_convex_mm"].get<double>() == doctest::Approx(c.x1 - c.x0));
  // Downward faces off the bed are the undersides of the hinge webs over their gaps: g_f long at
  // the base fold, at both concave folds of component 1 and (g_f / 2 each side) at its convex fold.
  const double expect = pp.g_f * ((80 - (40 + 2 * pp.g)) + 3 * (c.x1 - c.x0));
  CHECK(rep["flat_print"]["overhang_area_mm2"].get<double>() == doctest::Approx(expect).epsilon(1e-6));
  CHECK(rep["flat_print"]["height_mm"].get<double>() == doctest::Approx(pp.T));
  CHECK(rep.find("coverage") == rep.end());
  CHECK(rep["fold_check"]["ok"] == true);
  CHECK(rep["fold_check"]["poses"].get<int>() >= 91);
  const std::string md = read_text_file((r.dir / "single.report.md").string());
  CHECK(md.find("Fold check") != std::string::npos);
}

TEST_CASE("outputs: the report of a target design: Table 1, coverage, trimmed patches as the CLI says") {
  const Rendered r = render_example("bunny", "");
  INFO(r.cmd.out);
  REQUIRE(r.cmd.rc == 0);
  const auto rep = nlohmann::json::parse(read_text_file((r.dir / "bunny.report.json").string()));
  const auto& t1 = rep["table1"];
  // The paper's Table 1 ratio: the flat print's height over the target's.
  CHECK(t1["ratio"].get<double>() ==
        doctest::Approx(t1["print_height_mm"].get<double>() / t1["target_height_mm"].get<double>()));
  CHECK(t1["ratio"].get<double>() < 0.35);
  const Mesh stl = read_stl((r.dir / "bunny.stl").string());
  CHECK(t1["print_height_mm"].get<double>() == doctest::Approx(analyze(stl).bbox.max.z));
  const auto& cov = rep["coverage"];
  const double in_base = cov["target_in_base_mm3"], covered = cov["covered_mm3"], total = cov["target_volume_mm3"];
  CHECK(covered > 0);
  CHECK(covered < in_base);
  CHECK(cov["coverage"].get<double>() == doctest::Approx(covered / in_base));
  // Sampled on a 1 mm grid, the target's parts inside and outside the base box add up to its volume.
  CHECK(in_base + cov["target_outside_base_mm3"].get<double>() == doctest::Approx(total).epsilon(0.02));
  // The surface figure (SPEC §7): the hand layout reproduces most of the bunny's front (0.94 when
  // the issue was written), less of its surface all round (its back is hidden).
  const auto& surf = cov["surface"];
  CHECK(surf["samples"].get<int>() >= 50000);
  CHECK(surf["within_mm"].get<double>() == 1.0);
  CHECK(surf["front"].get<double>() > 0.85);
  CHECK(surf["front"].get<double>() <= 1.0);
  CHECK(surf["all"].get<double>() < surf["front"].get<double>());
  CHECK(surf["front_visible"].get<int>() < surf["in_base"].get<int>());
  int trimmed = 0, fallback = 0;
  for (const auto& pa : rep["patches"]) trimmed += pa["shape"] == "trimmed", fallback += pa["shape"] == "fallback";
  CHECK(r.cmd.out.find(std::to_string(trimmed) + " trimmed, " + std::to_string(fallback) + " kept their rectangle") !=
        std::string::npos);
  CHECK(fs::exists(r.dir / "bunny.3mf"));
  CHECK(rep.find("slicer") == rep.end());
}

TEST_CASE("outputs: PNG previews (folded with the target ghosted, 135 degrees, flat print) and fold frames") {
  const Rendered r = render_example("tree", "--previews --frames 3");
  INFO(r.cmd.out);
  REQUIRE(r.cmd.rc == 0);
  std::vector<std::string> images;
  for (const char* s : {".folded.png", ".135.png", ".print.png", ".fold_000.png", ".fold_001.png", ".fold_002.png"}) {
    CAPTURE(s);
    const std::string png = read_text_file((r.dir / (std::string("tree") + s)).string());
    REQUIRE(png.size() > 24);
    CHECK(png.compare(1, 3, "PNG") == 0);
    // IHDR: width and height, big-endian, at bytes 16..23.
    auto be32 = [&](size_t at) {
      return (uint32_t(uint8_t(png[at])) << 24) | (uint32_t(uint8_t(png[at + 1])) << 16) |
             (uint32_t(uint8_t(png[at + 2])) << 8) | uint32_t(uint8_t(png[at + 3]));
    };
    CHECK(be32(16) == 1200);
    CHECK(be32(20) == 900);
    images.push_back(png);
  }
  // Different angles draw different pictures; the first frame is the flat card, the last 90°.
  CHECK(images[0] != images[1]);
  CHECK(images[3] != images[5]);
  CHECK(!fs::exists(r.dir / ".tree.print_preview.scad"));
}
