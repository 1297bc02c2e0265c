// Planar geometry (paper §5 without a target; prototype analysis §3.2–3.4):
//  - every patch is a slab of thickness T with a T_f web on top over its hinge gaps
//    (g_f on the child side of concave folds, g_f/2 each side of convex folds, centred on the base fold);
//  - convex folds get the 45° bevel;
//  - every component's footprint, widened by g in X only (its ends are its own hinges), is cut
//    out of each ancestor patch it overlaps;
//  - where a component overhangs the patch its concave fold is hinged to, a full-thickness strip
//    g long is cut at that end so it does not fuse with unrelated material beyond.
#include "popup90/builder.hpp"

#include <algorithm>

#include "popup90/error.hpp"

namespace popup90 {

namespace {

using csg::Expr;
constexpr double kOverhangTol = 0.01;  // overhangs below this (interactive-drag residue) hang over a gap anyway

std::string ref_name(const Kinematics& k, PatchRef r) {
  if (r.component == 0) return r.kind == PatchKind::vertical ? "the base wall" : "the base floor";
  (void)k;
  return std::string("the ") + to_string(r.kind) + " patch of component " + std::to_string(r.component);
}

bool contains(const Rect& outer, const Rect& inner) {
  return inner.x0 >= outer.x0 && inner.x1 <= outer.x1 && inner.y0 >= outer.y0 && inner.y1 <= outer.y1;
}

}  // namespace

csg::Program build_planar(const Design& d, const Kinematics& k) {
  csg::Program prog;
  prog.name = d.name;
  prog.defaults = d.print;
  prog.card = k.card();
  const Expr g = Expr::of(csg::g), g_f = Expr::of(csg::g_f);
  const double margin = d.print.g + 1.0;  // x test for cuts that may matter when g is tuned

  std::vector<PatchRef> refs{{0, PatchKind::vertical}, {0, PatchKind::horizontal}};
  for (const auto& c : d.components) refs.push_back({c.id, PatchKind::vertical}), refs.push_back({c.id, PatchKind::horizontal});

  for (const PatchRef& r : refs) {
    const ComponentGeometry& cg = k.component(r.component);
    const Rect fr = k.flat_rect(r);
    csg::PatchSolid s;
    s.ref = r;
    s.pivot = k.pivot(r);
    const bool vert = r.kind == PatchKind::vertical;
    if (r.component == 0) {
      s.module = vert ? "base_wall" : "base_floor";
      s.slab = {0, cg.x1, 0, vert ? cg.a : -cg.b, g_f * 0.5, 0.0, false, {vert ? csg::kLip : 0.0, 0.0}};
      s.doc = std::string(vert ? "Base wall" : "Base floor") + ": x [0, " + fmt_len(cg.x1) + "], flat y [" +
              fmt_len(fr.y0) + ", " + fmt_len(fr.y1) + "]; the base fold web is centred on y = 0.";
    } else {
      s.module = "patch_" + std::to_string(r.component) + "_" + to_string(r.kind);
      const double yc = vert ? cg.Y_V : cg.Y_H;
      s.slab = {cg.x0, cg.x1, yc, cg.Y_C, g_f, g_f * 0.5, true, {csg::kLip, vert ? csg::kLip : 0.0}};
      const PatchRef sup = vert ? cg.floor_support : cg.wall_support;
      s.doc = std::string(vert ? "Vertical" : "Horizontal") + " patch of component " + std::to_string(r.component) +
              ": x [" + fmt_len(cg.x0) + ", " + fmt_len(cg.x1) + "], flat y [" + fmt_len(fr.y0) + ", " +
              fmt_len(fr.y1) + "]; concave fold at y = " + fmt_len(yc) + " hinged to " + ref_name(k, sup) +
              ", convex fold at y = " + fmt_len(cg.Y_C) + ".";
      // Overhang beyond the support of this patch's concave fold.
      const ComponentGeometry& sg = k.component(sup.component);
      const Expr y0 = vert ? Expr(yc - 1.0) : Expr(yc) - g, y1 = vert ? Expr(yc) + g : Expr(yc + 1.0);
      if (cg.x1 - sg.x1 > kOverhangTol)
        s.cuts.push_back({sg.x1, cg.x1 + 1.0, y0, y1,
                          "overhang beyond " + ref_name(k, sup) + " (x > " + fmt_len(sg.x1) + "): no hinge, gap g"});
      if (sg.x0 - cg.x0 > kOverhangTol)
        s.cuts.push_back({cg.x0 - 1.0, sg.x0, y0, y1,
                          "overhang beyond " + ref_name(k, sup) + " (x < " + fmt_len(sg.x0) + "): no hinge, gap g"});
    }
    // Cut-outs of descendants that overlap this patch in the flat state; a cut-out inside
    // another one already made (for every g) is skipped.
    std::vector<Rect> made;
    for (const auto& dg : k.components()) {
      if (dg.id == 0 || !k.is_ancestor(r.component, dg.id)) continue;
      const Rect f = k.footprint(dg.id);
      const double ylo = std::max(f.y0, fr.y0), yhi = std::min(f.y1, fr.y1);
      if (yhi - ylo <= 1e-9 || f.x1 + margin <= fr.x0 || f.x0 - margin >= fr.x1) continue;
      if (std::any_of(made.begin(), made.end(), [&](const Rect& m) { return contains(m, f); })) continue;
      made.push_back(f);
      s.cuts.push_back({Expr(f.x0) - g, Expr(f.x1) + g, f.y0, f.y1,
                        "cut-out of component " + std::to_string(dg.id) + " (footprint widened by g in x)"});
    }
    std::vector<csg::NodeP> parts{csg::slab_node(s.slab)};
    for (const auto& c : s.cuts) parts.push_back(csg::cut_node(c));
    s.body = parts.size() == 1 ? parts[0] : csg::subtract(parts);
    prog.patches.push_back(std::move(s));
  }
  return prog;
}

}  // namespace popup90
