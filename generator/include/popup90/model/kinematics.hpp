// Fold geometry of a design (SPEC §1–2): fold records, patch rectangles at 90°, flat footprints,
// the fold motion M_θ and the rigid per-patch poses. Everything else derives from this module.
#pragma once
#include <array>
#include <compare>
#include <string>
#include <unordered_map>
#include <vector>

#include "popup90/geom/vec.hpp"
#include "popup90/model/design.hpp"

namespace popup90 {

enum class PatchKind { vertical, horizontal };
const char* to_string(PatchKind k);

// A patch: component id and which of its two patches. The base (id 0) has the wall (vertical)
// and the floor (horizontal).
struct PatchRef {
  int component = 0;
  PatchKind kind = PatchKind::vertical;
  bool operator==(const PatchRef&) const = default;
  auto operator<=>(const PatchRef&) const = default;
};

// A concave fold line at 90°: origin, length u along X, free height v on its wall (+z) and
// free depth w on its floor (−y).
struct Fold {
  Vec3 origin{0, 0, 0};
  double u = 0, v = 0, w = 0;
};

// Axis-aligned rectangle in the flat state, (x, y') with y' the unfolded coordinate.
struct Rect {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  double width() const { return x1 - x0; }
  double length() const { return y1 - y0; }
};

struct ComponentGeometry {
  int id = 0;
  int parent = -1;  // -1 for the base
  FoldKind attach = FoldKind::base;
  int level = 0;                     // 0 base, 1 its children, ...
  double x0 = 0, x1 = 0;             // X range
  double a = 0, b = 0;               // height of V, depth of H (base: H and D)
  Fold attached;                     // the parent's fold F this component straddles (base: unused)
  Fold vfold, hfold;                 // fold at the foot of V(C) / at the back of H(C); base: both = base fold
  PatchRef floor_support;            // patch V(C)'s concave fold stands on: floor(F)
  PatchRef wall_support;             // patch H(C)'s concave fold hangs on: wall(F)
  double Y_V = 0, Y_C = 0, Y_H = 0;  // flat y' of the V fold, convex fold, H fold
  std::vector<int> children;         // ids, sorted by x0
};

// "the base wall", "the vertical patch of component 3".
std::string patch_name(PatchRef r);

// Paper Eq. 1 in popup90's frame: M_θ(x, y, z) = (x, y − z cos θ, z sin θ); θ in degrees.
Vec3 fold_motion(double theta_deg, const Vec3& p);

class Kinematics {
 public:
  explicit Kinematics(const Design& d);

  const std::vector<ComponentGeometry>& components() const { return comps_; }  // [0] = base
  const ComponentGeometry& component(int id) const;
  bool is_ancestor(int ancestor, int id) const;  // strict
  bool related(int a, int b) const { return a == b || is_ancestor(a, b) || is_ancestor(b, a); }

  // The fold of a component a child with this `attach` kind straddles.
  const Fold& fold_of(int id, FoldKind kind) const;
  // Patch rectangle corners at 90°: p0–p1 the concave fold, p3–p2 the convex fold (base: far edge).
  std::array<Vec3, 4> rect90(PatchRef p) const;
  // Concave fold origin of a patch at 90° (the point its pose rotates about).
  Vec3 pivot(PatchRef p) const;
  // Flat-state rectangle of a patch / of a whole component (its footprint).
  Rect flat_rect(PatchRef p) const;
  Rect footprint(int id) const;
  // Rigid pose taking the patch body from 90° to θ: horizontal patches translate by M_θ(o) − o,
  // vertical ones rotate about X by 90° − θ around their concave fold and move with it.
  Pose pose(PatchRef p, double theta_deg) const;
  // Flat card: x ∈ [0, U], y' ∈ [−D, H].
  Rect card() const;

 private:
  std::vector<ComponentGeometry> comps_;
  std::unordered_map<int, int> index_;  // id -> position in comps_
};

}  // namespace popup90
