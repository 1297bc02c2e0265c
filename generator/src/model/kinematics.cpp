#include "popup90/model/kinematics.hpp"

#include <algorithm>
#include <cmath>

#include "popup90/base/error.hpp"

namespace popup90 {

const char* to_string(PatchKind k) { return k == PatchKind::vertical ? "vertical" : "horizontal"; }

namespace {
double sind(double deg) { return std::sin(deg * M_PI / 180.0); }
double cosd(double deg) {
  // Exact at the angles a maker uses most, so M_90 is the identity and M_180 exactly flat.
  if (deg == 90.0) return 0.0;
  if (deg == 180.0) return -1.0;
  return std::cos(deg * M_PI / 180.0);
}
double sind_exact(double deg) {
  if (deg == 90.0) return 1.0;
  if (deg == 180.0) return 0.0;
  return sind(deg);
}
glm::dmat3 rot_x(double deg) {
  const double c = cosd(deg), s = sind_exact(deg);
  // glm is column-major: columns are the images of the unit axes.
  return glm::dmat3(Vec3(1, 0, 0), Vec3(0, c, s), Vec3(0, -s, c));
}
}  // namespace

Vec3 fold_motion(double theta, const Vec3& p) { return {p.x, p.y - p.z * cosd(theta), p.z * sind_exact(theta)}; }

Kinematics::Kinematics(const Design& d) {
  ComponentGeometry base;
  base.id = 0;
  base.x0 = 0;
  base.x1 = d.base.width;
  base.a = d.base.height;
  base.b = d.base.depth;
  base.vfold = base.hfold = base.attached = Fold{{0, 0, 0}, d.base.width, d.base.height, d.base.depth};
  base.floor_support = {0, PatchKind::horizontal};
  base.wall_support = {0, PatchKind::vertical};
  base.Y_V = -d.base.depth;
  base.Y_C = 0;
  base.Y_H = d.base.height;
  comps_.push_back(base);
  index_[0] = 0;

  for (const Component& c : d.components) {
    auto it = index_.find(c.parent);
    if (it == index_.end())
      throw Error("component " + std::to_string(c.id) + ": parent " + std::to_string(c.parent) +
                  " is not defined before it");
    const ComponentGeometry& P = comps_[it->second];
    ComponentGeometry g;
    g.id = c.id;
    g.parent = c.parent;
    g.attach = c.fold;
    g.level = P.level + 1;
    g.a = c.height;
    g.b = c.depth;
    const Fold& F = c.fold == FoldKind::base ? P.vfold : c.fold == FoldKind::vertical ? P.vfold : P.hfold;
    g.attached = F;
    g.x0 = F.origin.x + c.x;
    g.x1 = g.x0 + c.width;
    // SPEC §2: V fold O_F + (Δx, −b, 0), H fold O_F + (Δx, 0, a).
    g.vfold = {F.origin + Vec3(c.x, -c.depth, 0), c.width, c.height, F.w - c.depth};
    g.hfold = {F.origin + Vec3(c.x, 0, c.height), c.width, F.v - c.height, c.depth};
    // Supports: the patch under the V fold is the floor of F, the one behind the H fold its wall.
    switch (c.fold) {
      case FoldKind::base:
        g.floor_support = {0, PatchKind::horizontal};
        g.wall_support = {0, PatchKind::vertical};
        break;
      case FoldKind::vertical:  // F is P's V fold: wall V(P), floor = floor of P's own fold
        g.floor_support = P.floor_support;
        g.wall_support = {P.id, PatchKind::vertical};
        break;
      case FoldKind::horizontal:  // F is P's H fold: floor H(P), wall = wall of P's own fold
        g.floor_support = {P.id, PatchKind::horizontal};
        g.wall_support = P.wall_support;
        break;
    }
    g.Y_V = g.vfold.origin.y + g.vfold.origin.z;
    g.Y_H = g.hfold.origin.y + g.hfold.origin.z;
    g.Y_C = g.Y_V + c.height;
    index_[c.id] = static_cast<int>(comps_.size());
    comps_.push_back(g);
    comps_[index_[c.parent]].children.push_back(c.id);
  }
  for (auto& g : comps_)
    std::sort(g.children.begin(), g.children.end(), [&](int l, int r) { return component(l).x0 < component(r).x0; });
}

const ComponentGeometry& Kinematics::component(int id) const {
  auto it = index_.find(id);
  if (it == index_.end()) throw Error("no component " + std::to_string(id));
  return comps_[it->second];
}

bool Kinematics::is_ancestor(int ancestor, int id) const {
  for (int p = component(id).parent; p >= 0; p = component(p).parent)
    if (p == ancestor) return true;
  return false;
}

const Fold& Kinematics::fold_of(int id, FoldKind kind) const {
  const ComponentGeometry& g = component(id);
  return kind == FoldKind::horizontal ? g.hfold : g.vfold;
}

Vec3 Kinematics::pivot(PatchRef p) const {
  const ComponentGeometry& g = component(p.component);
  if (p.component == 0) return {0, 0, 0};
  return p.kind == PatchKind::vertical ? g.vfold.origin : g.hfold.origin;
}

std::array<Vec3, 4> Kinematics::rect90(PatchRef p) const {
  const ComponentGeometry& g = component(p.component);
  const Vec3 o = pivot(p);
  const Vec3 X(g.x1 - g.x0, 0, 0);
  // Vertical patches extend up (+z) from their concave fold, horizontal ones forward (−y).
  const Vec3 v = p.kind == PatchKind::vertical ? Vec3(0, 0, g.a) : Vec3(0, -g.b, 0);
  const Vec3 o0 = p.component == 0 ? Vec3(0, 0, 0) : o;
  return {o0, o0 + X, o0 + X + v, o0 + v};
}

Rect Kinematics::flat_rect(PatchRef p) const {
  const ComponentGeometry& g = component(p.component);
  if (p.component == 0) return p.kind == PatchKind::vertical ? Rect{g.x0, g.x1, 0, g.a} : Rect{g.x0, g.x1, -g.b, 0};
  return p.kind == PatchKind::vertical ? Rect{g.x0, g.x1, g.Y_V, g.Y_C} : Rect{g.x0, g.x1, g.Y_C, g.Y_H};
}

Rect Kinematics::footprint(int id) const {
  const ComponentGeometry& g = component(id);
  return {g.x0, g.x1, g.Y_V, g.Y_H};
}

Rect Kinematics::card() const { return footprint(0); }

std::string patch_name(PatchRef r) {
  if (r.component == 0) return r.kind == PatchKind::vertical ? "the base wall" : "the base floor";
  return std::string("the ") + to_string(r.kind) + " patch of component " + std::to_string(r.component);
}

Pose Kinematics::pose(PatchRef p, double theta) const {
  const Vec3 o = pivot(p);
  Pose r;
  if (p.kind == PatchKind::horizontal) {
    r.t = fold_motion(theta, o) - o;
  } else {
    r.R = rot_x(90.0 - theta);
    r.t = fold_motion(theta, o) - r.R * o;
  }
  return r;
}

}  // namespace popup90
