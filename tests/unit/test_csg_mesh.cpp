#include <doctest/doctest.h>

#include <cstdio>

#include "helpers.hpp"
#include "popup90/build/builder.hpp"
#include "popup90/csg/csg.hpp"
#include "popup90/geom/coverage.hpp"
#include "popup90/geom/mesh.hpp"
#include "popup90/geom/projection.hpp"
#include "popup90/layout/auto_layout.hpp"
#include "popup90/model/constraints.hpp"
#include "popup90/scad/scad_emitter.hpp"

using namespace popup90;

namespace {

// Axis-aligned box as 12 outward triangles.
void add_box(Mesh& m, Vec3 a, Vec3 b) {
  const uint32_t o = static_cast<uint32_t>(m.vertices.size());
  for (int i = 0; i < 8; ++i) m.vertices.push_back({i & 1 ? b.x : a.x, i & 2 ? b.y : a.y, i & 4 ? b.z : a.z});
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (auto& t : f) m.triangles.push_back({o + t[0], o + t[1], o + t[2]});
}

}  // namespace

TEST_SUITE("csg") {
  TEST_CASE("expressions print as readable OpenSCAD") {
    using csg::Expr;
    CHECK(scad_expr(Expr(10) - Expr::of(csg::g)) == "10 - $g");
    CHECK(scad_expr(Expr::of(csg::g_f) * 0.5) == "$g_f / 2");
    CHECK(scad_expr(Expr(-1.25) + Expr::of(csg::T, 2)) == "-1.25 + 2 * $T");
    CHECK(scad_expr(Expr(0)) == "0");
    CHECK(scad_expr(Expr(-0.0)) == "0");
    PrintParams p;
    p.g = 0.7;
    CHECK((Expr(10) - Expr::of(csg::g)).eval(p) == doctest::Approx(9.3));
  }

  TEST_CASE("analytic volume of one component matches the hand formula") {
    const Design d = test::make_design({80, 50, 40}, {{1, 0, FoldKind::base, 20, 40, 30, 20}});
    const Kinematics k(d);
    const csg::Program prog = build_program(d, k).program;
    const PrintParams p = d.print;
    const double T = p.T, Tf = p.T_f, gf = p.g_f, g = p.g;
    // Base: (card minus the hole of width 40 + 2g over the footprint length 50) x T, minus the
    // underside of the centred base-fold web outside the hole.
    const double base = (80 * 90 - (40 + 2 * g) * 50) * T - (80 - (40 + 2 * g)) * gf * (T - Tf);
    // A patch of length L with concave web g_f, convex web g_f/2 and a 45° bevel:
    auto patch = [&](double L) {
      const double body = (L - gf - gf / 2) * T - (T - gf / 2) * (T - gf / 2) / 2;  // bevel removes a triangle
      return 40 * (body + (gf + gf / 2) * Tf);
    };
    CHECK(csg::analytic_volume(prog, p) == doctest::Approx(base + patch(30) + patch(20)).epsilon(1e-12));
  }

  TEST_CASE("the builder cuts every component out of every ancestor patch it overlaps") {
    const Design d = test::tree_design();
    const Kinematics k(d);
    const csg::Program prog = build_program(d, k).program;
    REQUIRE(prog.patches.size() == 2 + 2 * d.components.size());
    auto cuts_of = [&](const std::string& module) {
      for (const auto& s : prog.patches)
        if (s.module == module) return csg::planar_body(s.body).value().cuts.size();
      FAIL("no module " << module);
      return size_t{0};
    };
    CHECK(cuts_of("base_floor") == 2);          // 1, and 2 which reaches below 1's footprint
    CHECK(cuts_of("base_wall") == 2);           // 1, and 3 which reaches above it
    CHECK(cuts_of("patch_1_vertical") == 2);    // 2 and 4 (4 reaches above 2's footprint)
    CHECK(cuts_of("patch_1_horizontal") == 1);  // 3
    CHECK(cuts_of("patch_3_vertical") == 2);    // overhang beyond H(1): gap g, and its web g_f
  }
}

TEST_SUITE("mesh") {
  TEST_CASE("a box is a closed manifold with its volume; two boxes are two components") {
    Mesh m;
    add_box(m, {0, 0, 0}, {2, 3, 4});
    MeshReport r = analyze(m);
    CHECK(r.closed_manifold());
    CHECK(r.components == 1);
    CHECK(r.volume == doctest::Approx(24));
    add_box(m, {5, 0, 0}, {6, 1, 1});
    r = analyze(m);
    CHECK(r.components == 2);
    CHECK(r.volume == doctest::Approx(25));
    CHECK(r.bbox.max.x == 6);
  }

  TEST_CASE("an open or non-manifold mesh is reported") {
    Mesh m;
    add_box(m, {0, 0, 0}, {1, 1, 1});
    m.triangles.pop_back();
    CHECK(analyze(m).boundary_edges == 3);
    Mesh two;
    add_box(two, {0, 0, 0}, {1, 1, 1});
    add_box(two, {1, 1, 0}, {2, 2, 1});  // touching along an edge
    // Weld by writing and reading back.
    write_stl_binary("edge_touch.stl", two);
    const MeshReport r = analyze(read_stl("edge_touch.stl"));
    std::remove("edge_touch.stl");
    CHECK(!r.closed_manifold());
    CHECK(r.nonmanifold_edges + r.nonmanifold_vertices > 0);
  }

  TEST_CASE("x intervals of a strip a shadow covers, and those it leaves clear") {
    // A bar x [2, 4] and a triangle whose slanted side crosses the strip y [5, 6] at x 7.727.
    const std::vector<Ring> rings{{{2, 0}, {4, 0}, {4, 10}, {2, 10}}, {{5, 0}, {8, 0}, {8, 5.5}}};
    const auto cover = x_cover_in_strip(rings, 0, 10, 5, 6);
    REQUIRE(cover.size() == 2);
    CHECK(cover[0].first == doctest::Approx(2));
    CHECK(cover[1].first == doctest::Approx(5 + 3 * 5 / 5.5).epsilon(1e-6));  // any point in the strip counts
    CHECK(cover[1].second == doctest::Approx(8));
    const auto clear = x_clear_in_strip(rings, 0, 10, 5, 6);
    REQUIRE(clear.size() == 3);
    CHECK(clear[0].first == 0);
    CHECK(clear[0].second == doctest::Approx(2));
    CHECK(clear[1].first == doctest::Approx(4));
    CHECK(clear[1].second == doctest::Approx(cover[1].first));
    CHECK(clear[2].first == doctest::Approx(8));
    CHECK(clear[2].second == 10);
    CHECK(x_clear_in_strip({}, 0, 10, 5, 6).size() == 1);
  }

  TEST_CASE("z intervals by ray parity") {
    Mesh m;
    add_box(m, {0, 0, 0}, {2, 2, 1});
    add_box(m, {0, 0, 3}, {2, 2, 5});
    const auto iv = z_intervals(m, 0.7, 1.1);
    REQUIRE(iv.size() == 2);
    CHECK(iv[0].first == doctest::Approx(0));
    CHECK(iv[0].second == doctest::Approx(1));
    CHECK(iv[1].second == doctest::Approx(5));
    CHECK(z_intervals(m, 3, 1).empty());
  }
}

namespace {
// An axis-aligned box as a closed mesh, faces outward.
popup90::Mesh box_mesh(popup90::Vec3 lo, popup90::Vec3 hi) {
  popup90::Mesh m;
  for (int c = 0; c < 8; ++c)
    m.vertices.push_back({(c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z});
  const uint32_t f[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                             {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  for (const auto& t : f) m.triangles.push_back({t[0], t[1], t[2]});
  return m;
}
}  // namespace

TEST_CASE("surface coverage: a box target against itself, half of it, and nothing near") {
  using popup90::Vec3;
  // A 10 mm cube in the base box: front-visible is its front face only (the back one faces away
  // and is hidden, the four along y are seen edge-on).
  const popup90::Mesh cube = box_mesh({0, -10, 0}, {10, 0, 10});
  const popup90::Box3 base{{0, -30, 0}, {40, 0, 40}};
  const auto same = popup90::surface_coverage(cube, {&cube}, base);
  CHECK(same.samples == 50000);
  CHECK(same.in_base == 50000);
  CHECK(same.front == doctest::Approx(50000 / 6.0).epsilon(0.03));
  CHECK(same.front_ratio() == 1.0);
  CHECK(same.all_ratio() == 1.0);
  // The left half (x <= 5): within 1 mm of it are the front face up to x = 6 (60 of 100 mm^2);
  // of all faces, the left one, the front, back, top and bottom up to x = 6, none of the right
  // (100 + 4 x 60 of 600 mm^2).
  const popup90::Mesh half = box_mesh({0, -10, 0}, {5, 0, 10});
  const auto h = popup90::surface_coverage(cube, {&half}, base);
  CHECK(h.front_ratio() == doctest::Approx(0.6).epsilon(0.03));
  CHECK(h.all_ratio() == doctest::Approx(340.0 / 600).epsilon(0.02));
  // The same figure on every run (a fixed seed).
  const auto again = popup90::surface_coverage(cube, {&half}, base);
  CHECK(again.covered == h.covered);
  CHECK(again.front_covered == h.front_covered);
  // A box 1.5 mm above the cube: no sample within 1 mm. 0.5 mm above: the top face and the top
  // 0.5 mm of the four sides.
  const popup90::Mesh above = box_mesh({0, -10, 11.5}, {10, 0, 20});
  CHECK(popup90::surface_coverage(cube, {&above}, base).covered == 0);
  const popup90::Mesh near = box_mesh({0, -10, 10.5}, {10, 0, 20});
  CHECK(popup90::surface_coverage(cube, {&near}, base).all_ratio() ==
        doctest::Approx(1.0 / 6 + 4 * 0.05 / 6).epsilon(0.05));
  // Samples outside the base box are not counted.
  const auto outside = popup90::surface_coverage(cube, {&cube}, {{20, -30, 0}, {40, 0, 40}});
  CHECK(outside.in_base == 0);
  CHECK(outside.front_ratio() == 0);
}

TEST_CASE("voxelize: a box's cells are full where their centres are inside it") {
  // A box x [1, 4], y [-3, 0], z [0.2, 2.2] on a 1 mm grid from (0, -4, 0): 3 x 3 x 2 full cells.
  const popup90::Mesh box = box_mesh({1, -3, 0.2}, {4, 0, 2.2});
  const popup90::VoxelGrid g = popup90::voxelize(box, {0, -4, 0}, 1.0, 5, 5, 4);
  size_t full = 0;
  for (size_t i = 0; i < 5; ++i)
    for (size_t j = 0; j < 5; ++j)
      for (size_t k = 0; k < 4; ++k) full += g.at(i, j, k);
  CHECK(full == 3 * 3 * 2);
  CHECK(g.at(1, 1, 1));   // centre (1.5, -2.5, 1.5)
  CHECK(!g.at(0, 1, 1));  // x 0.5: outside
  CHECK(!g.at(1, 0, 1));  // y -3.5: outside
  CHECK(g.at(1, 1, 0));   // z 0.5
  CHECK(!g.at(1, 1, 2));  // z 2.5: above it
}

TEST_CASE("automatic layout: one component carries a box's front, within the height cap") {
  // A box standing on the floor (sunk 1 mm) and into the wall (5 mm behind it), 25 mm in front.
  popup90::Design d;
  d.name = "box";
  d.base = {60, 45, 35};
  d.target = popup90::Target{"box.stl", 1, "z", {0, 0, 0}, true};
  const popup90::Mesh box = box_mesh({10, -25, -1}, {50, 5, 30});
  const popup90::layout::Proposal p = popup90::layout::propose(d, box);
  REQUIRE(p.components.size() >= 1);
  CHECK(p.front >= 0.9);
  CHECK(p.target_height == doctest::Approx(30));
  // Every relief within the cap: T + relief <= 0.35 of the height.
  CHECK(d.print.T + p.relief <= 0.35 * 30 + 1e-9);
  for (const auto& c : p.components) {
    CHECK(c.relief <= p.relief + 1e-9);
    CHECK(c.c.height >= 2 * d.print.T);
    CHECK(c.c.depth >= 2 * d.print.T);
  }
  d.components.clear();
  for (const auto& c : p.components) d.components.push_back(c.c);
  const popup90::Kinematics k(d);
  CHECK(popup90::check_constraints(d, k).empty());
  // The same proposal every time; a tighter cap keeps its reliefs shallower.
  CHECK(popup90::layout::propose(d, box).front == p.front);
  popup90::layout::Options tight;
  tight.ratio_cap = 0.2;
  const popup90::layout::Proposal t = popup90::layout::propose(d, box, tight);
  CHECK(d.print.T + t.relief <= 0.2 * 30 + 1e-9);
}

TEST_CASE("automatic layout: the staircase bound, known by construction") {
  popup90::Design d;
  d.name = "bound";
  d.base = {60, 45, 40};
  d.target = popup90::Target{"t.stl", 1, "z", {0, 0, 0}, true};
  // A box: one riser behind its front face carries all of it.
  const popup90::layout::Proposal box = popup90::layout::propose(d, box_mesh({10, -25, -1}, {50, 5, 30}));
  CHECK(box.bound >= 0.99);
  CHECK(box.front <= box.bound + 1e-9);
  // A block overhanging a lower one by 20 mm, twice the deepest relief the cap allows (0.35 of
  // 31 mm less T, and 1 mm): the staircase's risers recede as they rise, so a riser serving the
  // upper front is 20 mm in front of the lower one, or the upper one is out of reach. Each front
  // face is half the front; the bound keeps one and some rows of the other (the chains' relaxed
  // monotonicity), never both.
  popup90::Mesh two = box_mesh({10, -10, -1}, {50, 5, 15});
  const popup90::Mesh top = box_mesh({10, -30, 15.5}, {50, 5, 30});
  for (const auto& t : top.triangles) two.triangles.push_back({t[0] + 8, t[1] + 8, t[2] + 8});
  two.vertices.insert(two.vertices.end(), top.vertices.begin(), top.vertices.end());
  const popup90::layout::Proposal over = popup90::layout::propose(d, two);
  CHECK(over.bound < 0.8);
  CHECK(over.bound > 0.45);
  CHECK(over.front <= over.bound + 1e-9);
  // With a cap deep enough for the overhang, both faces are within reach.
  popup90::layout::Options deep;
  deep.ratio_cap = 0.9;
  CHECK(popup90::layout::propose(d, two, deep).bound >= 0.99);
}
