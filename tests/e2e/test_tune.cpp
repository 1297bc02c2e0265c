// Tuning for a printer and filament (issue 8): the calibration plate rendered by openscad is one
// closed solid per piece whose hinge webs measure T_f x g_f, with labels; profiles round-trip and
// change what generate writes, the Customizer's parameter sets included.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "checks.hpp"

using namespace popup90;
using namespace popup90::test;
namespace fs = std::filesystem;

namespace {

const std::string bin = POPUP90_BIN;

// Thickness profile through a piece, along y at x (or along x at y with `along_x`), probed every
// 5 µm: runs of (nearly) constant thickness and top, from s0 to s1 on the probed axis.
struct Run {
  double s0, s1, thickness, top;
};
std::vector<Run> thickness_runs(const Mesh& m, double at, double from, double to, bool along_x = false) {
  const double step = 0.005;
  std::vector<Run> runs;
  for (double s = from + step / 2; s < to; s += step) {
    double top = 0;
    const double t = along_x ? measured_thickness(m, s, at, &top) : measured_thickness(m, at, s, &top);
    if (!runs.empty() && std::abs(runs.back().thickness - t) < 1e-3 && std::abs(runs.back().top - top) < 1e-3)
      runs.back().s1 = s;
    else
      runs.push_back({s, s, t, top});
  }
  return runs;
}

// The web of a concave piece: the one stretch thinner than the patches, between two full patches.
void check_concave_piece(const Mesh& piece, double T, double T_f, double g_f) {
  const MeshReport r = analyze(piece);
  INFO("piece at x " << r.bbox.min.x << ", y " << r.bbox.min.y << ": T " << T << ", g_f " << g_f);
  CHECK(r.closed_manifold());
  CHECK(r.bbox.max.y - r.bbox.min.y == doctest::Approx(2 * 14 + g_f).epsilon(1e-4));
  // 1 mm in from the side, clear of the label.
  const auto runs = thickness_runs(piece, r.bbox.min.x + 1, r.bbox.min.y, r.bbox.max.y);
  REQUIRE(runs.size() == 3);
  CHECK(runs[0].thickness == doctest::Approx(T).epsilon(1e-4));
  CHECK(runs[2].thickness == doctest::Approx(T).epsilon(1e-4));
  CHECK(runs[1].thickness == doctest::Approx(T_f).epsilon(1e-3));        // the hinge web ...
  CHECK(runs[1].top == doctest::Approx(T).epsilon(1e-4));                // ... on the top face
  CHECK(runs[1].s1 - runs[1].s0 == doctest::Approx(g_f).epsilon(0.03));  // within the 5 µm probe step
  CHECK(runs[0].s1 - runs[0].s0 == doctest::Approx(14).epsilon(1e-3));
}

// Pieces in plate order: rows of ascending y, left to right.
std::vector<Mesh> pieces_in_order(const Mesh& plate) {
  auto pieces = split_components(plate);
  std::sort(pieces.begin(), pieces.end(), [](const Mesh& a, const Mesh& b) {
    const Box3 ba = analyze(a).bbox, bb = analyze(b).bbox;
    if (std::abs(ba.min.y - bb.min.y) > 1) return ba.min.y < bb.min.y;
    return ba.min.x < bb.min.x;
  });
  return pieces;
}

}  // namespace

TEST_CASE("tune: the calibration plate is one labelled solid per piece, each hinge web T_f x g_f") {
  const fs::path dir = fs::absolute("plate"), bare = fs::absolute("plate_unlabelled");
  fs::remove_all(dir), fs::remove_all(bare);
  const std::string sweeps = " --T 1:1:3 --g_f 0.2:0.3:0.5 --T_f 0.25 --piece-T 2 --piece-g_f 0.5 --g 0.6 -q";
  const Cmd c = run(bin + " calibrate -o " + dir.string() + sweeps + " --slice");
  INFO(c.out);
  REQUIRE(c.rc == 0);
  CHECK(c.out.find("8 pieces") != std::string::npos);
  // PrusaSlicer slices it without a complaint (labels and hinge gaps included).
  CHECK(fs::file_size(dir / "calibrate.gcode") > 100000);
  CHECK(c.out.find("g of filament") != std::string::npos);
  CHECK(c.out.find("prusa-slicer:") == std::string::npos);
  const Mesh plate = read_stl((dir / "calibrate.stl").string());
  const MeshReport r = analyze(plate);
  CHECK(r.closed_manifold());
  CHECK(r.components == 3 * 2 + 2);
  CHECK(r.bbox.min.z == doctest::Approx(0).epsilon(1e-6));
  CHECK(r.bbox.max.z == doctest::Approx(3 + 0.4).epsilon(1e-4));  // the thickest piece and its label
  CHECK(r.bbox.max.x - r.bbox.min.x <= 220);
  CHECK(r.bbox.max.y - r.bbox.min.y <= 220);

  const auto pieces = pieces_in_order(plate);
  REQUIRE(pieces.size() == 8);
  const double Ts[] = {1, 2, 3}, gs[] = {0.2, 0.5};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) check_concave_piece(pieces[2 * i + j], Ts[i], 0.25, gs[j]);

  {  // the convex piece: T_f web over g_f, 45-degree bevels either side
    const Mesh& convex = pieces[6];
    const Box3 b = analyze(convex).bbox;
    const double x = b.min.x + 1, fold = b.min.y + 14 + 0.25;
    double top = 0;
    CHECK(measured_thickness(convex, x, fold, &top) == doctest::Approx(0.25).epsilon(1e-3));
    CHECK(top == doctest::Approx(2).epsilon(1e-4));
    for (double d : {0.4, 1.0, 1.5})  // beyond the gap the body thickens at 45 degrees, up to T
      for (double side : {-1.0, 1.0})
        CHECK(measured_thickness(convex, x, fold + side * d, &top) == doctest::Approx(d).epsilon(1e-3));
    CHECK(measured_thickness(convex, x, fold + 3, &top) == doctest::Approx(2).epsilon(1e-4));
  }
  {  // the g-gap piece: a flap free by g on three sides, hinged on the fourth
    const Mesh& gap = pieces[7];
    const Box3 b = analyze(gap).bbox;
    // Across the flap (x) in the middle of its body: frame, gap g, flap, gap g, frame.
    const double y = b.min.y + 14 + 0.5 + 5;
    const auto across = thickness_runs(gap, y, b.min.x, b.max.x, true);
    REQUIRE(across.size() == 5);
    CHECK(across[1].thickness == 0);
    CHECK(across[3].thickness == 0);
    CHECK(across[1].s1 - across[1].s0 == doctest::Approx(0.6).epsilon(0.03));
    CHECK(across[3].s1 - across[3].s0 == doctest::Approx(0.6).epsilon(0.03));
    CHECK(across[2].s1 - across[2].s0 == doctest::Approx(24 - 8).epsilon(1e-3));
    // Along the flap (y) at its centre: frame, hinge web over g_f, flap body, gap g, frame.
    const auto along = thickness_runs(gap, (b.min.x + b.max.x) / 2 + 0.3, b.min.y + 14 - 1, b.max.y);
    REQUIRE(along.size() >= 4);
    CHECK(along[1].thickness == doctest::Approx(0.25).epsilon(1e-3));
    CHECK(along[1].s1 - along[1].s0 == doctest::Approx(0.5).epsilon(0.03));
    const auto hole = std::find_if(along.begin() + 2, along.end(), [](const Run& u) { return u.thickness == 0; });
    REQUIRE(hole != along.end());
    CHECK(hole->s1 - hole->s0 == doctest::Approx(0.6).epsilon(0.03));
  }
  {  // the labels are there: the same plate without them has less volume and is T high
    const Cmd u = run(bin + " calibrate -o " + bare.string() + sweeps + " --label 0");
    INFO(u.out);
    REQUIRE(u.rc == 0);
    const MeshReport ru = analyze(read_stl((bare / "calibrate.stl").string()));
    CHECK(ru.components == 8);
    CHECK(ru.bbox.max.z == doctest::Approx(3).epsilon(1e-6));
    MESSAGE("labels add " << r.volume - ru.volume << " mm3 to the plate (" << ru.volume << " mm3 bare)");
    CHECK(r.volume - ru.volume > 8 * 5.0);  // every piece carries at least two lines of 0.4 mm letters
  }
  {  // the .scad is parametric: its sweeps re-render to the other plate shape
    const Mesh m = openscad_render((dir / "calibrate.scad").string(), "resweep.stl",
                                   {"T_sweep=[2, 0, 2]", "g_f_sweep=[0.3, 0.1, 0.5]", "label_height=0"});
    const MeshReport rr = analyze(m);
    CHECK(rr.closed_manifold());
    CHECK(rr.components == 1 * 3 + 2);
    const auto ps = pieces_in_order(m);
    for (int j = 0; j < 3; ++j) check_concave_piece(ps[j], 2, 0.25, 0.3 + 0.1 * j);
  }
}

TEST_CASE("tune: a calibration plate that cannot be printed is refused, nothing written") {
  const fs::path dir = fs::absolute("plate_bad");
  fs::remove_all(dir);
  struct Bad {
    std::string args, message;
  } bad[] = {
      {"--T 1:0.5:6", "does not fit the bed"},
      {"--T 0.2:0.1:0.5", "T_f = 0.2 must be between 0 and the thinnest T, 0.2"},
      {"--T 0.1:0.1:0.5", "--T: 0.1 mm is below 0.2 mm, the smallest patch thickness popup90 makes"},
      {"--T_f 1e-320", "--T_f: 1e-320 mm is below 0.05 mm, the smallest hinge web thickness popup90 makes"},
      {"--g_f 0.1:0.01:0.7", "more than 12 values"},
      {"--g_f 0.7:0.1:0.1", "need FROM <= TO and a STEP > 0"},
      {"--T two", "expected FROM:STEP:TO"},
      {"--bed 100,100", "does not fit the bed (100 x 100 mm)"},
      {"--profile nope", "no profile \"nope\""},
  };
  for (const auto& b : bad) {
    const Cmd c = run("POPUP90_PROFILES=" + (dir.parent_path() / "no_profiles.json").string() + " " + bin +
                      " calibrate -o " + dir.string() + " " + b.args);
    INFO(b.args << ": " << c.out);
    CHECK(c.rc == 2);
    CHECK(c.out.find(b.message) != std::string::npos);
    CHECK(!fs::exists(dir / "calibrate.stl"));
  }
}

TEST_CASE("tune: a profile round-trips and changes the generated parameters and parameter sets") {
  const fs::path profiles = fs::absolute("profiles/popup90/profiles.json");
  fs::remove_all(fs::absolute("profiles"));
  const std::string env = "POPUP90_PROFILES=" + profiles.string() + " ";
  auto p90 = [&](const std::string& args) { return run(env + bin + " " + args); };

  Cmd c = p90("profile list");
  CHECK(c.rc == 0);
  CHECK(c.out.find("no profiles") != std::string::npos);
  c = p90("profile save eTPU-95A@0.4mm --T 2.4 --g_f 0.3");
  INFO(c.out);
  REQUIRE(c.rc == 0);
  c = p90("profile save eTPU-95A@0.4mm --T_f 0.25");  // updates one value, keeps the others
  REQUIRE(c.rc == 0);
  REQUIRE(p90("profile save stiff --T 3").rc == 0);
  c = p90("profile list");
  CHECK(c.out.find("eTPU-95A@0.4mm: T 2.4, T_f 0.25, g_f 0.3") != std::string::npos);
  CHECK(c.out.find("stiff: T 3") != std::string::npos);
  const auto stored = nlohmann::json::parse(read_text_file(profiles.string()));
  CHECK(stored["profiles"]["eTPU-95A@0.4mm"]["T"] == 2.4);

  // generate --profile: the file's defaults are the profile's values; -D wins over it.
  const fs::path out = fs::absolute("profiled");
  fs::remove_all(out);
  c = p90("generate " + example("single") + " --profile eTPU-95A@0.4mm -o " + out.string());
  INFO(c.out);
  REQUIRE(c.rc == 0);
  const std::string scad = read_text_file((out / "single.scad").string());
  CHECK(scad.find("\nT = 2.4;") != std::string::npos);
  CHECK(scad.find("\nT_f = 0.25;") != std::string::npos);
  CHECK(scad.find("\ng_f = 0.3;") != std::string::npos);
  CHECK(scad.find("\ng = 0.5;") != std::string::npos);  // not in the profile: the design's
  c = p90("generate " + example("single") + " --profile eTPU-95A@0.4mm -D T=3 -o " + out.string() + "/d");
  REQUIRE(c.rc == 0);
  CHECK(read_text_file((out / "d/single.scad").string()).find("\nT = 3;") != std::string::npos);

  // The Customizer's parameter sets: the design's values and every profile.
  const fs::path plain = fs::absolute("plain");
  fs::remove_all(plain);
  REQUIRE(p90("generate " + example("single") + " -o " + plain.string()).rc == 0);
  const fs::path sets = plain / "single.json";
  auto j = nlohmann::json::parse(read_text_file(sets.string()));
  CHECK(j["fileFormatVersion"] == "1");
  CHECK(j["parameterSets"]["design"]["T"] == "2");
  CHECK(j["parameterSets"]["eTPU-95A@0.4mm"]["T"] == "2.4");
  CHECK(j["parameterSets"]["eTPU-95A@0.4mm"]["g_f"] == "0.3");
  CHECK(j["parameterSets"]["stiff"]["T"] == "3");
  // openscad -p/-P applies a set exactly as -D does, and it changes the solid.
  const std::string s = (plain / "single.scad").string();
  std::vector<std::string> args{"-o", fs::absolute("by_set.stl").string(), "-p", sets.string(), "-P", "eTPU-95A@0.4mm",
                                s};
  const OpenscadRun r = run_openscad(find_openscad(""), args);
  INFO(r.log);
  REQUIRE(r.exit_code == 0);
  const double by_set = analyze(read_stl("by_set.stl")).volume;
  const double by_d = analyze(openscad_render(s, "by_d.stl", {"T=2.4", "T_f=0.25", "g_f=0.3"})).volume;
  const double by_default = analyze(openscad_render(s, "by_default.stl", {})).volume;
  CHECK(by_set == doctest::Approx(by_d).epsilon(1e-7));
  CHECK(std::abs(by_set - by_default) > 100);

  // A set the maker saved from the Customizer survives regeneration; a deleted profile's set goes.
  j["parameterSets"]["mine"] = {{"T", "2.2"}};
  write_file_atomic(sets.string(), j.dump(4));
  REQUIRE(p90("profile delete stiff").rc == 0);
  REQUIRE(p90("generate " + example("single") + " -o " + plain.string()).rc == 0);
  j = nlohmann::json::parse(read_text_file(sets.string()));
  CHECK(j["parameterSets"]["mine"]["T"] == "2.2");
  CHECK(!j["parameterSets"].contains("stiff"));
  CHECK(j["parameterSets"].contains("eTPU-95A@0.4mm"));

  // Bad input names the file, the profile or the value.
  c = p90("generate " + example("single") + " --profile nope -o " + plain.string());
  CHECK(c.rc == 2);
  CHECK(c.out.find("no profile \"nope\" in " + profiles.string() + " (saved: eTPU-95A@0.4mm)") != std::string::npos);
  c = p90("profile save design --T 2");
  CHECK(c.rc == 2);
  CHECK(c.out.find("\"design\" names the design's own values") != std::string::npos);
  c = p90("profile save thin --T 0.2");  // T_f 0.2 (default) would not be below T
  CHECK(c.rc == 2);
  CHECK(c.out.find("T_f = 0.2 must be less than T = 0.2") != std::string::npos);
  c = p90("profile save empty");
  CHECK(c.rc == 2);
  CHECK(c.out.find("give at least one value") != std::string::npos);
  write_file_atomic(profiles.string(), "{\"profiles\": {\"x\": {\"T\": \"thick\"}}}");
  c = p90("profile list");
  CHECK(c.rc == 2);
  CHECK(c.out.find(profiles.string() + ": profiles.x.T: expected a number (mm)") != std::string::npos);
  write_file_atomic(sets.string(), "not json");
  c = run("POPUP90_PROFILES=" + (profiles.parent_path() / "none.json").string() + " " + bin + " generate " +
          example("single") + " -o " + plain.string());
  CHECK(c.rc == 2);
  CHECK(c.out.find("single.json: exists and is not popup90's parameter sets file") != std::string::npos);
  CHECK(read_text_file(sets.string()) == "not json");
}
