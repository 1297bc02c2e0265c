// The fold check (popup90 verify): the shipped examples fold from 180° to 90° without collisions,
// and a body forced into a neighbour is caught at the angle it starts to cross.
#include <functional>

#include <nlohmann/json.hpp>

#include "checks.hpp"
#include "popup90/verify/fold_check.hpp"
#include "popup90/verify/printability.hpp"

using namespace popup90;
using namespace popup90::test;
namespace fs = std::filesystem;

namespace {

// An axis-aligned box as 12 outward triangles, its corners placed by `place`.
void add_box(
    Mesh& m, Vec3 lo, Vec3 hi, const std::function<Vec3(const Vec3&)>& place = [](const Vec3& v) { return v; }) {
  const auto n = static_cast<uint32_t>(m.vertices.size());
  for (int c = 0; c < 8; ++c)
    m.vertices.push_back(place({(c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z}));
  // Outward-facing triangles of the unit cube's corners (bit 0: x, bit 1: y, bit 2: z).
  const uint32_t f[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                             {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  for (const auto& t : f) m.triangles.push_back({n + t[0], n + t[1], n + t[2]});
}

// A box given in the 90° frame, laid into the flat frame of patch `r` (as its body would be).
Mesh box_in_flat_frame(const Kinematics& k, PatchRef r, Vec3 lo, Vec3 hi) {
  Mesh m;
  const Pose to_flat = k.pose(r, 180.0);
  add_box(m, lo, hi, [&](const Vec3& v) { return to_flat.apply(v); });
  return m;
}

}  // namespace

TEST_CASE("verify: the examples fold from 180 to 90 degrees without collisions") {
  for (const char* ex : {"single", "siblings", "tree", "bunny", "torus", "tower"}) {
    CAPTURE(ex);
    const Cmd c = run(std::string(POPUP90_BIN) + " verify " + example(ex));
    INFO(c.out);
    CHECK(c.rc == 0);
    CHECK(c.out.find("folds from 180 to 90 degrees") != std::string::npos);
    CHECK(c.out.find("printable") != std::string::npos);
    CHECK(c.out.find("NOT printable") == std::string::npos);
  }
}

TEST_CASE("verify: printability measures the hinge webs and catches a strip thinner than the nozzle") {
  // Two siblings 1.2 mm apart: their cut-outs (each widened by g = 0.5) leave 0.2 mm of base between
  // them, less than the 0.4 mm nozzle. check refuses it; verify --allow-invalid measures the print.
  const std::string design = "thin_strip.popup.json";
  write_file_atomic(design,
                    R"({"format": "popup90/1", "name": "thin_strip", "base": {"width": 60, "height": 40, "depth": 30},
    "components": [{"id": 1, "parent": 0, "fold": "base", "x": 10, "width": 20, "height": 20, "depth": 15},
                   {"id": 2, "parent": 0, "fold": "base", "x": 31.2, "width": 20, "height": 20, "depth": 15}]})");
  CHECK(run(std::string(POPUP90_BIN) + " check " + design).rc == 1);
  const Cmd c = run(std::string(POPUP90_BIN) + " verify --allow-invalid " + design);
  INFO(c.out);
  CHECK(c.rc == 1);
  CHECK(c.out.find("strip of material narrower than the nozzle") != std::string::npos);
  CHECK(c.out.find("NOT printable") != std::string::npos);

  // The hinge webs of a valid design, measured on its mesh: T_f thick, as long as the hinges.
  Prepared p = prepare(example("single"));
  const Verification v = verify(p);
  CHECK(v.ok());
  REQUIRE(v.print.hinges.size() == 5);
  for (const auto& h : v.print.hinges) {
    CAPTURE(h.name);
    CHECK(h.thickness == doctest::Approx(p.design.print.T_f).epsilon(1e-4));
    CHECK(h.pieces >= 1);
  }
  // The base fold is cut by component 1 (x 20..60 widened by g): 80 − 41 mm of it is hinge.
  CHECK(v.print.hinges[0].length == doctest::Approx(80 - 41).epsilon(0.01));
  CHECK(v.print.hinges[1].length == doctest::Approx(40).epsilon(0.01));
}

TEST_CASE("verify: printability holds for a hinge gap below the nozzle where the target trims the body away") {
  // The torus ring leaves its patches' convex fold bare over x 18..36: there no web is kept (it
  // would stand alone, 0.2 mm wide with g_f = 0.2 < nozzle 0.4, and hang as a flap). The tower at 0.2 too: its rounded
  // meshes have edges of zero length, which the fold check skips (CGAL's segment-triangle test asserted on them).
  for (const auto& c : {std::pair<std::string, double>{"torus", 0.2}, {"torus", 0.3}, {"tower", 0.2}}) {
    INFO(c.first << " at g_f " << c.second);
    Prepared p = prepare(example(c.first), {{"g_f", c.second}});
    const Verification v = verify(p);
    for (const auto& pr : v.print.problems) FAIL_CHECK(pr);
    CHECK(v.print.ok());
    CHECK(v.fold.ok());
    for (const auto& h : v.print.hinges)
      if (h.pieces) CHECK(h.thickness == doctest::Approx(0.2).epsilon(1e-4));
  }
}

TEST_CASE("verify: a hinge web has body on both sides, and a web beside nothing is caught as a flap") {
  // Trimmed patches keep a web only where the bodies on both sides of its fold meet it.
  for (const char* ex : {"torus", "bunny"}) {
    CAPTURE(ex);
    Prepared p = prepare(example(ex));
    const Verification v = verify(p);
    CHECK(v.print.ok());
    for (const auto& h : v.print.hinges) {
      CAPTURE(h.name);
      CHECK(h.flap == 0);
    }
    if (std::string(ex) == "torus") {
      // Component 1 spans x 18..82; the ring meets its folds over some 10-30 mm only.
      for (size_t i = 1; i < v.print.hinges.size(); ++i) {
        CAPTURE(v.print.hinges[i].name);
        CHECK(v.print.hinges[i].length > 5);
        CHECK(v.print.hinges[i].length < 40);
      }
    }
  }
  // A print whose wall stops 10 mm short of the end of the base fold's web: floor, web and wall
  // as boxes in the print frame (bed at z = 0, the web at the top).
  Prepared p = prepare(example("single"));
  const PrintParams& q = p.design.print;
  Mesh m;
  const double h = q.g_f / 2;
  add_box(m, {0, -30, 0}, {80, -h, q.T});
  add_box(m, {0, -h, q.T - q.T_f}, {80, h, q.T});
  add_box(m, {0, h, 0}, {70, 40, q.T});
  const Printability pr = check_printability(p.kin, q, m);
  REQUIRE(pr.hinges.size() >= 1);
  CHECK(pr.hinges[0].name == "the base fold");
  CHECK(pr.hinges[0].flap == doctest::Approx(10).epsilon(0.01));
  bool caught = false;
  for (const auto& s : pr.problems)
    caught |=
        s.find("the base fold: the hinge web at x [70") != std::string::npos && s.find("(a flap)") != std::string::npos;
  CHECK(caught);
}

TEST_CASE("verify: the fold check does not depend on what the native engine evaluated before it") {
  // render --verify evaluates the print and the report before the fold check, verify does not.
  // Meshes rounded from lazy exact numbers used to differ between the two, and edges rounded to a
  // point were taken for crossings: at g_f = 0.3 render --verify saw the bunny's base wall cross
  // V(2) at 180 degrees, verify did not. Both must give the same, correct answer.
  const std::string design = example("bunny");
  const fs::path stl = fs::absolute("b.stl");
  const Cmd v = run(std::string(POPUP90_BIN) + " verify -D g_f=0.3 " + design);
  const Cmd r =
      run(std::string(POPUP90_BIN) + " render -q --verify --force -D g_f=0.3 -o " + stl.string() + " " + design);
  INFO(v.out << "\n---\n" << r.out);
  for (const Cmd* c : {&v, &r}) {
    CHECK(c->out.find(" cross at ") == std::string::npos);
    CHECK(c->out.find(" touch at ") == std::string::npos);
  }
  const auto at = v.out.find("closest ");
  REQUIRE(at != std::string::npos);
  const double closest = std::stod(v.out.substr(at + 8));
  const auto report = nlohmann::json::parse(read_text_file((stl.parent_path() / "b.report.json").string()));
  CHECK(report["fold_check"]["ok"] == true);
  CHECK(report["fold_check"]["closest"]["clearance_mm"].get<double>() == doctest::Approx(closest).epsilon(1e-3));
  CHECK(closest > 0.005);
}

TEST_CASE("verify: a body forced into a neighbour is caught") {
  Prepared p = prepare(example("single"));
  const FoldCheck good = fold_check(p);
  CHECK(good.ok());
  CHECK(good.poses >= 91);
  REQUIRE(good.measured);
  // Flat, a component is g away from the cut-out around it: the closest approach is about g.
  CHECK(good.closest.clearance > 0.1);
  CHECK(good.closest.clearance <= p.design.print.g + 1e-6);

  // A block on the back of component 1's vertical patch, reaching past its side (where the wall
  // has no cut-out) and through the wall (y = 0) at 90°.
  const ComponentGeometry& c = p.kin.component(1);
  std::vector<PatchBody> bodies;
  for (size_t i = 0; i < p.program.patches.size(); ++i)
    bodies.push_back({p.program.patches[i].ref, p.engine->eval(p.program, p.program.patches[i].body).mesh()});
  const PatchRef v{1, PatchKind::vertical};
  const double y0 = c.vfold.origin.y, zmid = c.vfold.origin.z + c.a / 2;
  for (auto& b : bodies) {
    if (!(b.ref == v)) continue;
    const Mesh block = box_in_flat_frame(p.kin, v, {c.x1 - 5, y0 - 1, zmid - 2}, {c.x1 + 5, 5.0, zmid + 2});
    const uint32_t base = static_cast<uint32_t>(b.flat.vertices.size());
    b.flat.vertices.insert(b.flat.vertices.end(), block.vertices.begin(), block.vertices.end());
    for (auto t : block.triangles) b.flat.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  const FoldCheck bad = check_fold(p.kin, p.design.print, bodies);
  CHECK_FALSE(bad.ok());
  bool wall = false;
  for (const auto& f : bad.interferences) {
    INFO(f.a << " / " << f.b << " at " << f.theta);
    if ((f.a == "the base wall" || f.b == "the base wall") &&
        (f.a.find("component 1") != std::string::npos || f.b.find("component 1") != std::string::npos)) {
      wall = true;
      // The block starts at the patch's back and reaches 5 mm behind the wall: it crosses before 90°.
      CHECK(f.theta > 90.0);
      CHECK(f.theta < 180.0);
    }
  }
  CHECK(wall);
}
