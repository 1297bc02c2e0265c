// End to end: the real popup90 binary and the real openscad render each planar example; the
// meshes must be closed, manifold, in one piece, and match the analytic solid.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "checks.hpp"

using namespace popup90;
namespace fs = std::filesystem;

namespace {

using namespace popup90::test;

void render_example(const std::string& name) {
  const fs::path out = fs::absolute("e2e_out") / name;
  fs::remove_all(out);
  const std::string stl = (out / (name + ".stl")).string();
  const Cmd c = run(std::string(POPUP90_BIN) + " render " + example(name) + " --engine openscad -o " + stl);
  INFO(c.out);
  REQUIRE(c.rc == 0);
  CHECK(c.out.find("openscad 2") != std::string::npos);  // the openscad time is reported

  const Prepared prep = prepare(example(name));
  const PrintParams p = prep.design.print;
  const Mesh m = read_stl(stl);
  // The flat pattern beside it: to scale, one mountain fold per component, a valley per hinge piece.
  {
    const std::string svg = read_text_file((out / (name + ".svg")).string());
    auto count = [&](const std::string& what) {
      size_t n = 0;
      for (size_t at = svg.find(what); at != std::string::npos; at = svg.find(what, at + 1)) ++n;
      return n;
    };
    const Rect card = prep.kin.card();
    char size[96];
    std::snprintf(size, sizeof size, "width=\"%.3fmm\" height=\"%.3fmm\"", card.width(), card.length());
    CHECK(svg.find(size) != std::string::npos);
    size_t valleys = hinge_pieces(prep.kin, p, 0, PatchKind::vertical).size();
    for (const auto& g : prep.kin.components())
      if (g.id != 0)
        valleys += hinge_pieces(prep.kin, p, g.id, PatchKind::vertical).size() +
                   hinge_pieces(prep.kin, p, g.id, PatchKind::horizontal).size();
    CHECK(count("class=\"mountain\"") == prep.design.components.size());
    CHECK(count("class=\"valley\"") == valleys);
    CHECK(count("class=\"cut\"") >= 1 + prep.design.components.size());  // the card and the gaps around every component
  }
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

  // The native engine (the default, --engine auto) renders the same solid.
  const std::string nstl = (out / "native" / (name + ".stl")).string();
  const Cmd nc = run(std::string(POPUP90_BIN) + " render " + example(name) + " -o " + nstl);
  INFO(nc.out);
  REQUIRE(nc.rc == 0);
  CHECK(nc.out.find("engine auto: native") != std::string::npos);
  const Mesh nm = read_stl(nstl);
  CHECK(analyze(nm).closed_manifold());
  CHECK(analyze(nm).volume == doctest::Approx(analytic).epsilon(1e-3));
  check_thickness_field(nm, prep, p);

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
  // popup90 render --part folded gives the same solid, after checking it against the posed patch bodies.
  const Cmd fr = run(std::string(POPUP90_BIN) + " render " + example(name) + " --part folded --theta 135 -q -o " +
                     (out / "render135" / "f.stl").string());
  INFO(fr.out);
  REQUIRE(fr.rc == 0);
  const MeshReport a = analyze(f135), b = analyze(read_stl((out / "render135" / "f.stl").string()));
  CHECK(b.volume == doctest::Approx(a.volume).epsilon(1e-6));
  CHECK(glm::length(b.bbox.min - a.bbox.min) < 1e-4);
  CHECK(glm::length(b.bbox.max - a.bbox.max) < 1e-4);
}

}  // namespace

TEST_CASE("render single") { render_example("single"); }
TEST_CASE("render siblings") { render_example("siblings"); }
TEST_CASE("render tree") { render_example("tree"); }

TEST_CASE("a standalone file renders the same solid without the library beside it") {
  const fs::path out = generate_into("e2e_out/standalone", "--standalone " + example("tree"));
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
  {
    std::ofstream(bad) << R"({"format": "popup90/1", "base": {"width": 80, "height": 50, "depth": 40}, "components": [
      {"id": 7, "parent": 0, "fold": "base", "x": 20, "width": 40, "height": 1.5, "depth": 20}]})";
  }
  const Cmd chk = run(std::string(POPUP90_BIN) + " check " + bad.string());
  CHECK(chk.rc == 1);
  CHECK(chk.out.find("component 7: minimum height: height 1.5 < T = 2.0") != std::string::npos);
  const Cmd ren = run(std::string(POPUP90_BIN) + " render " + bad.string() + " -o " + (out / "bad.stl").string());
  CHECK(ren.rc == 1);
  CHECK(!fs::exists(out / "bad.stl"));
}
