// End to end: the real popup90 binary and the real openscad render each planar example; the
// meshes must be closed, manifold, in one piece, and match the analytic solid.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "popup90/constraints.hpp"
#include "popup90/mesh.hpp"
#include "popup90/openscad_runner.hpp"
#include "popup90/pipeline.hpp"

using namespace popup90;
namespace fs = std::filesystem;

namespace {

struct Cmd {
  int rc;
  std::string out;
};

Cmd run(const std::string& cmd) {
  const std::string log = "e2e_cmd.log";
  const int st = std::system((cmd + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, ss.str()};
}

std::string example(const std::string& name) { return std::string(POPUP90_SOURCE_DIR) + "/examples/" + name + "/" + name + ".popup.json"; }

// Runs openscad on a generated file the way a maker would, with -D definitions.
Mesh openscad_render(const std::string& scad, const std::string& stl, const std::vector<std::string>& defs) {
  std::vector<std::string> args{"-o", stl, "--export-format", "binstl"};
  for (const auto& d : defs) args.insert(args.end(), {"-D", d});
  args.push_back(scad);
  const OpenscadRun r = run_openscad(find_openscad(""), args, false);
  INFO(r.log);
  REQUIRE(r.exit_code == 0);
  for (const auto& p : r.problems) FAIL_CHECK("openscad: " << p);
  return read_stl(stl);
}

double measured_thickness(const Mesh& m, double x, double y, double* top) {
  double t = 0;
  *top = -1e9;
  for (auto [z0, z1] : z_intervals(m, x, y)) t += z1 - z0, *top = std::max(*top, z1);
  return t;
}

double expected_thickness(const csg::Program& prog, const PrintParams& p, double x, double y) {
  double t = 0;
  for (const auto& s : prog.patches) t += csg::analytic_thickness(s, p, x, y);
  return t;
}

// The mesh's thickness field equals the analytic one on a grid (away from discontinuities).
void check_thickness_field(const Mesh& m, const Prepared& prep, const PrintParams& p) {
  const Rect c = prep.kin.card();
  int probed = 0;
  for (double x = c.x0 + 0.1234; x < c.x1; x += 0.937)
    for (double y = c.y0 + 0.0789; y < c.y1; y += 0.913) {
      const double e = expected_thickness(prep.program, p, x, y);
      bool smooth = true;
      for (double dx : {-0.06, 0.06})
        for (double dy : {-0.06, 0.06}) smooth &= std::abs(expected_thickness(prep.program, p, x + dx, y + dy) - e) < 1e-12;
      if (!smooth) continue;
      double top;
      const double got = measured_thickness(m, x, y, &top);
      INFO("at x = " << x << ", y = " << y);
      CHECK(got == doctest::Approx(e).epsilon(1e-4));
      if (e > 0) CHECK(top == doctest::Approx(p.T).epsilon(1e-5));
      ++probed;
    }
  CHECK(probed > 1000);
}

// Every hinge web is exactly T_f thick at the top surface; the slab beside it is T.
void check_hinges(const Mesh& m, const Prepared& prep, const PrintParams& p) {
  auto web = [&](double x, double y, const char* what) {
    double top;
    const double t = measured_thickness(m, x, y, &top);
    INFO(what << " at x = " << x << ", y = " << y);
    CHECK(t == doctest::Approx(p.T_f).epsilon(1e-4));
    CHECK(top == doctest::Approx(p.T).epsilon(1e-5));
  };
  auto longest = [](const std::vector<HingePiece>& v) {
    REQUIRE(!v.empty());
    return *std::max_element(v.begin(), v.end(), [](auto& a, auto& b) { return a.x1 - a.x0 < b.x1 - b.x0; });
  };
  const auto base_piece = longest(hinge_pieces(prep.kin, p, 0, PatchKind::vertical));
  web((base_piece.x0 + base_piece.x1) / 2, p.g_f / 4, "base fold web (wall side)");
  web((base_piece.x0 + base_piece.x1) / 2, -p.g_f / 4, "base fold web (floor side)");
  for (const auto& g : prep.kin.components()) {
    if (g.id == 0) continue;
    const auto pv = longest(hinge_pieces(prep.kin, p, g.id, PatchKind::vertical));
    const auto ph = longest(hinge_pieces(prep.kin, p, g.id, PatchKind::horizontal));
    web((pv.x0 + pv.x1) / 2, g.Y_V + p.g_f / 2, "concave web of V");
    web((ph.x0 + ph.x1) / 2, g.Y_H - p.g_f / 2, "concave web of H");
    web((g.x0 + g.x1) / 2, g.Y_C - p.g_f / 4, "convex web, V side");
    web((g.x0 + g.x1) / 2, g.Y_C + p.g_f / 4, "convex web, H side");
    double top;
    CHECK(measured_thickness(m, (pv.x0 + pv.x1) / 2, g.Y_V + p.g_f + 0.3, &top) == doctest::Approx(p.T).epsilon(1e-4));
  }
}

void render_example(const std::string& name) {
  const fs::path out = fs::absolute("e2e_out") / name;
  fs::remove_all(out);
  const std::string stl = (out / (name + ".stl")).string();
  const Cmd c = run(std::string(POPUP90_BIN) + " render " + example(name) + " -o " + stl);
  INFO(c.out);
  REQUIRE(c.rc == 0);
  CHECK(c.out.find("openscad 2") != std::string::npos);  // the openscad time is reported

  const Prepared prep = prepare(example(name));
  const PrintParams p = prep.design.print;
  const Mesh m = read_stl(stl);
  const MeshReport r = analyze(m);
  INFO(r.summary());
  CHECK(r.closed_manifold());
  CHECK(r.components == 1);
  CHECK(r.degenerate_triangles == 0);
  // Bounding box: the flat card plus T, bed at z = 0.
  const Rect card = prep.kin.card();
  CHECK(r.bbox.min.x == doctest::Approx(card.x0).epsilon(1e-5));
  CHECK(r.bbox.max.x == doctest::Approx(card.x1).epsilon(1e-5));
  CHECK(r.bbox.min.y == doctest::Approx(card.y0).epsilon(1e-5));
  CHECK(r.bbox.max.y == doctest::Approx(card.y1).epsilon(1e-5));
  CHECK(std::abs(r.bbox.min.z) < 1e-6);
  CHECK(r.bbox.max.z == doctest::Approx(p.T).epsilon(1e-6));
  // Volume: the analytic volume of slabs minus cuts, within 1% (in practice far closer).
  const double analytic = csg::analytic_volume(prep.program, p);
  MESSAGE(name << ": volume " << r.volume << " mm3, analytic " << analytic << " mm3, rel. error "
               << std::abs(r.volume - analytic) / analytic);
  CHECK(r.volume == doctest::Approx(analytic).epsilon(0.01));
  CHECK(std::abs(r.volume - analytic) / analytic < 1e-3);
  check_thickness_field(m, prep, p);
  check_hinges(m, prep, p);

  // -D T=3 on the generated file changes the volume as the formula predicts.
  const std::string scad = (out / (name + ".scad")).string();
  const Mesh m3 = openscad_render(scad, (out / "T3.stl").string(), {"T=3"});
  const MeshReport r3 = analyze(m3);
  PrintParams p3 = p;
  p3.T = 3;
  const double analytic3 = csg::analytic_volume(prep.program, p3);
  CHECK(r3.closed_manifold());
  CHECK(r3.components == 1);
  CHECK(r3.volume == doctest::Approx(analytic3).epsilon(0.01));
  CHECK((r3.volume - r.volume) == doctest::Approx(analytic3 - analytic).epsilon(0.01));
  CHECK(r3.bbox.max.z == doctest::Approx(3).epsilon(1e-6));
  check_thickness_field(m3, prep, p3);

  // The same file renders folded at 90 and 135 degrees without errors or warnings.
  const Mesh f90 = openscad_render(scad, (out / "folded90.stl").string(), {"part=\"folded\"", "theta=90"});
  const MeshReport rf = analyze(f90);
  // Popped up: base wall slab behind y = 0, floor slab under z = 0, patches rigid: no overlap.
  CHECK(rf.bbox.min.x == doctest::Approx(0).epsilon(1e-6));
  CHECK(rf.bbox.max.x == doctest::Approx(card.x1).epsilon(1e-6));
  CHECK(rf.bbox.min.y == doctest::Approx(-prep.design.base.depth).epsilon(1e-6));
  CHECK(rf.bbox.max.y == doctest::Approx(p.T).epsilon(1e-6));
  CHECK(rf.bbox.min.z == doctest::Approx(-p.T).epsilon(1e-6));
  CHECK(rf.bbox.max.z == doctest::Approx(prep.design.base.height).epsilon(1e-6));
  CHECK(rf.volume == doctest::Approx(r.volume).epsilon(0.01));
  const Mesh f135 = openscad_render(scad, (out / "folded135.stl").string(), {"part=\"folded\"", "theta=135"});
  CHECK(!f135.triangles.empty());
}

}  // namespace

TEST_CASE("render single") { render_example("single"); }
TEST_CASE("render siblings") { render_example("siblings"); }
TEST_CASE("render tree") { render_example("tree"); }

TEST_CASE("a standalone file renders the same solid without the library beside it") {
  const fs::path out = fs::absolute("e2e_out") / "standalone";
  fs::remove_all(out);
  const Cmd c = run(std::string(POPUP90_BIN) + " generate --standalone " + example("tree") + " -o " + out.string());
  INFO(c.out);
  REQUIRE(c.rc == 0);
  CHECK(!fs::exists(out / "popup90.scad"));
  const Mesh m = openscad_render((out / "tree.scad").string(), (out / "tree.stl").string(), {});
  const Prepared prep = prepare(example("tree"));
  CHECK(analyze(m).volume == doctest::Approx(csg::analytic_volume(prep.program, prep.design.print)).epsilon(1e-3));
}

TEST_CASE("an edited .scad is not overwritten without --force; a violating design is refused") {
  const fs::path out = fs::absolute("e2e_out") / "guard";
  fs::remove_all(out);
  const std::string gen = std::string(POPUP90_BIN) + " generate " + example("single") + " -o " + out.string();
  REQUIRE(run(gen).rc == 0);
  REQUIRE(run(gen).rc == 0);  // unchanged: regenerating is fine
  { std::ofstream(out / "single.scad", std::ios::app) << "// my tweak\n"; }
  const Cmd refused = run(gen);
  CHECK(refused.rc == 2);
  CHECK(refused.out.find("was edited since popup90 wrote it") != std::string::npos);
  CHECK(run(gen + " --force").rc == 0);

  const fs::path bad = out / "bad.popup.json";
  { std::ofstream(bad) << R"({"format": "popup90/1", "base": {"width": 80, "height": 50, "depth": 40}, "components": [
      {"id": 7, "parent": 0, "fold": "base", "x": 20, "width": 40, "height": 1.5, "depth": 20}]})"; }
  const Cmd chk = run(std::string(POPUP90_BIN) + " check " + bad.string());
  CHECK(chk.rc == 1);
  CHECK(chk.out.find("component 7: minimum height: height 1.5 < T = 2.0") != std::string::npos);
  const Cmd ren = run(std::string(POPUP90_BIN) + " render " + bad.string() + " -o " + (out / "bad.stl").string());
  CHECK(ren.rc == 1);
  CHECK(!fs::exists(out / "bad.stl"));
}
