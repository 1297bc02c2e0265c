// Content keys (csg/node_key.hpp) and the native engine's cache keyed by them: a node is found
// again by what it is, a module whose body changed is evaluated anew, and the engine keeps no
// program between calls.
#include <doctest/doctest.h>

#include "helpers.hpp"
#include "popup90/csg/csg.hpp"
#include "popup90/csg/node_key.hpp"
#include "popup90/model/kinematics.hpp"
#include "popup90/native/native_engine.hpp"

using namespace popup90;

namespace {
csg::NodeP box(double x0, double x1, const std::string& comment = {}) {
  return csg::box_node({x0, x1, 0.0, 10.0, 0.0, 10.0}, comment);
}
}  // namespace

TEST_SUITE("csg") {
  TEST_CASE("node keys follow content, not address, comments or module names") {
    csg::Program prog;
    csg::NodeKeys keys(prog);
    CHECK(keys(box(0, 5)) == keys(box(0, 5)));
    CHECK(keys(box(0, 5, "a comment")) == keys(box(0, 5, "another")));
    CHECK_FALSE(keys(box(0, 5)) == keys(box(0, 5.000001)));
    CHECK_FALSE(keys(csg::unite({box(0, 5), box(3, 8)})) == keys(csg::unite({box(3, 8), box(0, 5)})));
    CHECK_FALSE(keys(csg::subtract({box(0, 5), box(3, 8)})) == keys(csg::unite({box(0, 5), box(3, 8)})));
    // An expression of a print parameter is not the number it has today.
    CHECK_FALSE(keys(csg::box_node({0.0, csg::Expr::of(csg::g), 0.0, 1.0, 0.0, 1.0})) ==
                keys(csg::box_node({0.0, 0.5, 0.0, 1.0, 0.0, 1.0})));
    // A call is its body: two names for one body are one key, one name for two bodies two keys.
    prog.modules = {{"a", "", box(0, 5)}, {"b", "", box(0, 5)}, {"c", "", box(0, 6)}};
    csg::NodeKeys k2(prog);
    CHECK(k2(csg::call("a")) == k2(csg::call("b")));
    CHECK_FALSE(k2(csg::call("a")) == k2(csg::call("c")));
    CHECK_FALSE(k2(csg::call("a")) == k2(box(0, 5)));  // a call is not its body's node
    CHECK_THROWS(k2(csg::call("missing")));
  }

  TEST_CASE("the native engine answers for a module's body as it is now") {
    PrintParams p;
    NativeEngine e(p, nullptr);
    csg::Program prog;
    prog.modules = {{"m", "", box(0, 5)}};
    const csg::NodeP use = csg::unite({csg::call("m"), box(20, 21)});
    CHECK(e.volume(prog, use) == doctest::Approx(500 + 100));
    // The builder rewrites a module after a question about it (merge_sweeps): the same node, asked
    // again, is the new body's solid, not the one cached under the module's name.
    prog.modules[0].body = box(0, 7);
    CHECK(e.volume(prog, use) == doctest::Approx(700 + 100));
    // Another program with the same content is served from the cache, by content.
    csg::Program other;
    other.modules = {{"renamed", "", box(0, 7)}};
    CHECK(e.volume(other, csg::unite({csg::call("renamed"), box(20, 21)})) == doctest::Approx(800));
    const auto pieces = e.pieces(other, csg::unite({csg::call("renamed"), box(20, 21)}));
    REQUIRE(pieces.size() == 2);
    CHECK(pieces[0].max.x - pieces[0].min.x + pieces[1].max.x - pieces[1].min.x == doctest::Approx(8));
    // Solids no question used since the last forget_unused() go; the ones in use stay.
    e.forget_unused();
    CHECK(e.volume(other, box(0, 7)) == doctest::Approx(700));
    CHECK(e.forget_unused() == 1);
    CHECK(e.forget_unused() == 0);
    CHECK(e.serves(p, nullptr));
    PrintParams q = p;
    q.g += 0.1;
    CHECK_FALSE(e.serves(q, nullptr));
  }

  TEST_CASE("after an edit the native engine computes only what the edit changed") {
    PrintParams p;
    NativeEngine e(p, nullptr);
    csg::Program prog;
    auto cut = [](double x0, double x1) { return csg::box_node({x0, x1, 2.0, 8.0, -1.0, 11.0}); };
    const csg::NodeP slab = box(0, 50);
    const double full = e.volume(prog, csg::subtract({slab, cut(5, 10), cut(20, 25), cut(100, 101)}));
    CHECK(full == doctest::Approx(5000 - 2 * 300));
    const size_t before = e.computed();
    // The same tree built anew: nothing to compute.
    CHECK(e.volume(prog, csg::subtract({box(0, 50), cut(5, 10), cut(20, 25), cut(100, 101)})) == doctest::Approx(full));
    CHECK(e.computed() == before);
    // A cut moved where it misses the slab: only the new box, not the subtraction.
    CHECK(e.volume(prog, csg::subtract({slab, cut(5, 10), cut(20, 25), cut(200, 201)})) == doctest::Approx(full));
    CHECK(e.computed() == before + 1);
    // The last cut that reaches the slab changed: its box and one step (slab − first cut is kept).
    const size_t mid = e.computed();
    CHECK(e.volume(prog, csg::subtract({slab, cut(5, 10), cut(30, 36), cut(200, 201)})) ==
          doctest::Approx(5000 - 300 - 360));
    CHECK(e.computed() == mid + 2);
    // The same solid inside a union above it is found again too.
    const size_t after = e.computed();
    CHECK(e.volume(prog, csg::unite({csg::subtract({slab, cut(5, 10), cut(30, 36), cut(300, 301)}), box(60, 61)})) ==
          doctest::Approx(5000 - 660 + 100));
    CHECK(e.computed() == after + 3);  // the moved box, box(60, 61) and the union
  }

  // The fold pose has one reference, the fold model (Kinematics::pose, paper Eq. 1); the native
  // engine's exact to_flat / to_folded must be it at 180° / its inverse, for every patch.
  TEST_CASE("the native engine's exact poses are the fold model's") {
    const Design d = test::tree_design();
    const Kinematics k(d);
    NativeEngine engine(d.print, nullptr);
    const csg::Program prog;
    for (const auto& c : k.components()) {
      for (PatchKind kind : {PatchKind::vertical, PatchKind::horizontal}) {
        const PatchRef r{c.id, kind};
        CAPTURE(patch_name(r));
        // A box at 90° on the patch's rectangle, 1 mm thick on its inner side.
        const auto q = k.rect90(r);
        Box3 b{q[0], q[0]};
        for (const Vec3& v : q) b.min = glm::min(b.min, v), b.max = glm::max(b.max, v);
        b.min -= Vec3(0.5), b.max += Vec3(0.5);
        const csg::NodeP at90 = csg::box_node({b.min.x, b.max.x, b.min.y, b.max.y, b.min.z, b.max.z});
        const Mesh flat = engine.eval(prog, csg::to_flat(kind, k.pivot(r), at90)).mesh();
        const Pose to_flat = k.pose(r, 180);
        Box3 want{to_flat.apply(b.min), to_flat.apply(b.min)};
        for (int i = 0; i < 8; ++i) {
          const Vec3 v =
              to_flat.apply({(i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z});
          want.min = glm::min(want.min, v), want.max = glm::max(want.max, v);
        }
        const Box3 got = analyze(flat).bbox;
        for (int a = 0; a < 3; ++a) {
          CHECK(got.min[a] == doctest::Approx(want.min[a]).epsilon(1e-12));
          CHECK(got.max[a] == doctest::Approx(want.max[a]).epsilon(1e-12));
        }
        // And back: to_folded undoes it exactly.
        const Mesh back =
            engine.eval(prog, csg::to_folded(kind, k.pivot(r), csg::to_flat(kind, k.pivot(r), at90))).mesh();
        CHECK(analyze(back).bbox.min == b.min);
        CHECK(analyze(back).bbox.max == b.max);
      }
    }
  }
}
