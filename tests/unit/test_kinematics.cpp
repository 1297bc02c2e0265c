#include <doctest/doctest.h>

#include "helpers.hpp"
#include "popup90/model/kinematics.hpp"

using namespace popup90;
using popup90::test::make_design;

namespace {

double dist(const Vec3& a, const Vec3& b) { return glm::length(a - b); }

std::vector<Design> designs() {
  return {test::tree_design(),
          make_design({120, 60, 50}, {{1, 0, FoldKind::base, 10, 25, 35, 20},
                                      {2, 0, FoldKind::base, 45, 30, 45, 25},
                                      {3, 0, FoldKind::base, 85, 25, 25, 15}}),
          // deep chain alternating the fold kinds
          make_design({100, 90, 80}, {{1, 0, FoldKind::base, 10, 80, 60, 50},
                                      {2, 1, FoldKind::horizontal, 5, 60, 15, 30},
                                      {3, 2, FoldKind::vertical, 5, 40, 10, 8},
                                      {4, 3, FoldKind::vertical, 3, 20, 6, 5},
                                      {5, 1, FoldKind::vertical, 50, 20, 30, 12}})};
}

}  // namespace

TEST_SUITE("kinematics") {
  TEST_CASE("M_90 is the identity and M_180 is flat (wall onto y in [0, H])") {
    for (const Vec3 p : {Vec3(1, 2, 3), Vec3(-4.5, -7, 11), Vec3(0, 0, 0)}) {
      const Vec3 m90 = fold_motion(90, p);
      CHECK(m90 == p);
      const Vec3 m180 = fold_motion(180, p);
      CHECK(m180 == Vec3(p.x, p.y + p.z, 0));
    }
    // A wall point at height z unfolds to y = z.
    CHECK(fold_motion(180, Vec3(3, 0, 40)).y == 40);
  }

  TEST_CASE("SPEC section 2 formulas at 90 degrees") {
    const Design d = test::tree_design();
    const Kinematics k(d);
    const auto& c1 = k.component(1);
    CHECK(c1.vfold.origin == Vec3(15, -30, 0));
    CHECK(c1.hfold.origin == Vec3(15, 0, 40));
    CHECK(c1.vfold.w == doctest::Approx(20));  // 50 - 30 free floor in front
    CHECK(c1.hfold.v == doctest::Approx(30));  // 70 - 40 free wall above
    CHECK(c1.Y_V == -30);
    CHECK(c1.Y_H == 40);
    CHECK(c1.Y_C == 10);
    // Child on the vertical fold: a step in front of V(1), standing on the base floor.
    const auto& c2 = k.component(2);
    CHECK(c2.vfold.origin == Vec3(25, -40, 0));
    CHECK(c2.hfold.origin == Vec3(25, -30, 20));
    CHECK(c2.floor_support == PatchRef{0, PatchKind::horizontal});
    CHECK(c2.wall_support == PatchRef{1, PatchKind::vertical});
    // Child on the horizontal fold: on top of H(1), leaning on the base wall.
    const auto& c3 = k.component(3);
    CHECK(c3.vfold.origin == Vec3(75, -15, 40));
    CHECK(c3.hfold.origin == Vec3(75, 0, 55));
    CHECK(c3.floor_support == PatchRef{1, PatchKind::horizontal});
    CHECK(c3.wall_support == PatchRef{0, PatchKind::vertical});
    // Grandchild on 2's horizontal fold leans on V(1), the wall of 2's own fold.
    CHECK(k.component(4).wall_support == PatchRef{1, PatchKind::vertical});
    CHECK(k.component(4).floor_support == PatchRef{2, PatchKind::horizontal});
    // Flat footprint: y' in [Y_V, Y_H], convex at Y_V + a.
    const Rect f2 = k.footprint(2);
    CHECK(f2.y0 == -40);
    CHECK(f2.y1 == -10);
    CHECK(k.component(2).Y_C == -20);
  }

  TEST_CASE("at every angle each component's V and H patches share the convex fold") {
    for (const Design& d : designs()) {
      const Kinematics k(d);
      for (const auto& g : k.components()) {
        if (g.id == 0) continue;
        const auto V = k.rect90({g.id, PatchKind::vertical}), H = k.rect90({g.id, PatchKind::horizontal});
        CHECK(dist(V[2], H[2]) < 1e-12);
        CHECK(dist(V[3], H[3]) < 1e-12);
        for (double th = 90; th <= 180; th += 2.5) {
          const Pose pv = k.pose({g.id, PatchKind::vertical}, th), ph = k.pose({g.id, PatchKind::horizontal}, th);
          CHECK(dist(pv.apply(V[2]), ph.apply(H[2])) < 1e-9);
          CHECK(dist(pv.apply(V[3]), ph.apply(H[3])) < 1e-9);
          // The linear map of Eq. 1 agrees with the rigid poses on every patch plane.
          CHECK(dist(pv.apply(V[2]), fold_motion(th, V[2])) < 1e-9);
        }
      }
    }
  }

  TEST_CASE("at every angle every concave fold lies on the parent patch it names") {
    for (const Design& d : designs()) {
      const Kinematics k(d);
      for (const auto& g : k.components()) {
        if (g.id == 0) continue;
        struct Fold2 {
          PatchRef self, support;
        };
        for (const Fold2 f : {Fold2{{g.id, PatchKind::vertical}, g.floor_support},
                              Fold2{{g.id, PatchKind::horizontal}, g.wall_support}}) {
          const auto r = k.rect90(f.self);
          const auto s = k.rect90(f.support);
          // At 90° the concave fold line lies in the support's plane, inside its rectangle's span
          // across the fold (x may overhang the support).
          const Vec3 n = glm::cross(s[1] - s[0], s[3] - s[0]);
          CHECK(std::abs(glm::dot(r[0] - s[0], n)) < 1e-6);
          CHECK(std::abs(glm::dot(r[1] - s[0], n)) < 1e-6);
          const Vec3 across = s[3] - s[0];
          const double t = glm::dot(r[0] - s[0], across) / glm::dot(across, across);
          CHECK(t >= -1e-12);
          CHECK(t <= 1 + 1e-12);
          for (double th = 90; th <= 180; th += 2.5) {
            const Pose a = k.pose(f.self, th), b = k.pose(f.support, th);
            CHECK(dist(a.apply(r[0]), b.apply(r[0])) < 1e-9);
            CHECK(dist(a.apply(r[1]), b.apply(r[1])) < 1e-9);
          }
        }
      }
    }
  }

  TEST_CASE("poses are rigid, identity at 90, and flatten every patch at 180") {
    for (const Design& d : designs()) {
      const Kinematics k(d);
      for (const auto& g : k.components())
        for (PatchKind kind : {PatchKind::vertical, PatchKind::horizontal}) {
          const PatchRef ref{g.id, kind};
          const Pose p90 = k.pose(ref, 90);
          CHECK(p90.R == glm::dmat3(1.0));
          CHECK(dist(p90.t, Vec3(0)) < 1e-12);
          for (double th : {97.0, 123.4, 150.0, 180.0}) {
            const glm::dmat3 R = k.pose(ref, th).R;
            const glm::dmat3 I = glm::transpose(R) * R;
            for (int i = 0; i < 3; ++i)
              for (int j = 0; j < 3; ++j) CHECK(std::abs(I[i][j] - (i == j)) < 1e-12);
          }
          const Pose flat = k.pose(ref, 180);
          const Rect fr = k.flat_rect(ref);
          for (const Vec3& c : k.rect90(ref)) {
            const Vec3 q = flat.apply(c);
            CHECK(std::abs(q.z) < 1e-9);
            CHECK(q.y >= fr.y0 - 1e-9);
            CHECK(q.y <= fr.y1 + 1e-9);
            CHECK(std::abs(q.y - fold_motion(180, c).y) < 1e-9);
          }
          // The slab behind/below the visible face lands below the bed plane z = 0 when flat.
          const auto r = k.rect90(ref);
          const Vec3 behind = kind == PatchKind::vertical ? Vec3(0, 1, 0) : Vec3(0, 0, -1);
          CHECK(flat.apply((r[0] + r[2]) * 0.5 + behind).z == doctest::Approx(-1));
        }
    }
  }
}
