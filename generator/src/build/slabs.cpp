// Step 1: every patch's slab (thickness T, the T_f hinge web over its gaps, the 45° bevel at
// convex folds), its documentation, and the overhang gaps where it reaches past its support.
#include "build_state.hpp"
#include "popup90/base/error.hpp"

namespace popup90::build {

std::vector<csg::Cut> concave_end_gaps(PatchRef r, const ComponentGeometry& cg, double x0, double x1) {
  const bool vert = r.kind == PatchKind::vertical;
  const double yc = vert ? cg.Y_V : cg.Y_H;
  // Vertical patches run toward +y from their concave end, horizontal ones toward -y.
  auto gap = [&](const Expr& len, const char* why) -> csg::Cut {
    return {x0, x1, vert ? Expr(yc - 1.0) : Expr(yc - kBlock) - len, vert ? Expr(yc + kBlock) + len : Expr(yc + 1.0),
            why};
  };
  return {gap(g, "gap g"), gap(g_f, "its hinge web (g_f) cut too, so no flap of it is left")};
}

csg::PatchSolid slab_patch(Build& b, PatchRef r) {
  const ComponentGeometry& cg = b.k.component(r.component);
  const Rect fr = b.k.flat_rect(r);
  csg::PatchSolid s;
  s.ref = r;
  s.pivot = b.k.pivot(r);
  const bool vert = r.kind == PatchKind::vertical;
  if (r.component == 0) {
    s.module = vert ? "base_wall" : "base_floor";
    s.slab = {0, cg.x1, 0, vert ? cg.a : -cg.b, g_f * 0.5, 0.0, false, {vert ? csg::kLip : 0.0, 0.0}};
    s.doc = std::string(vert ? "Base wall" : "Base floor") + ": x [0, " + fmt_len(cg.x1) + "], flat y [" +
            fmt_len(fr.y0) + ", " + fmt_len(fr.y1) + "]; the base fold web is centred on y = 0.";
    return s;
  }
  s.module = "patch_" + short_name(r);
  const double yc = vert ? cg.Y_V : cg.Y_H;
  s.slab = {cg.x0, cg.x1, yc, cg.Y_C, g_f, g_f * 0.5, true, {csg::kLip, vert ? csg::kLip : 0.0}};
  const PatchRef sup = vert ? cg.floor_support : cg.wall_support;
  s.doc = std::string(vert ? "Vertical" : "Horizontal") + " patch of component " + std::to_string(r.component) +
          ": x [" + fmt_len(cg.x0) + ", " + fmt_len(cg.x1) + "], flat y [" + fmt_len(fr.y0) + ", " + fmt_len(fr.y1) +
          "]; concave fold at y = " + fmt_len(yc) + " hinged to " + patch_name(sup) +
          ", convex fold at y = " + fmt_len(cg.Y_C) + ".";
  const ComponentGeometry& sg = b.k.component(sup.component);
  std::vector<csg::Cut>& gaps = b.patch[r].gaps;
  if (cg.x1 - sg.x1 > kOverhangTol)
    for (const auto& c : concave_end_gaps(r, cg, sg.x1, cg.x1 + 1.0))
      gaps.push_back({c.x0, c.x1, c.y0, c.y1,
                      "overhang beyond " + patch_name(sup) + " (x > " + fmt_len(sg.x1) + "): no hinge, " + c.why});
  if (sg.x0 - cg.x0 > kOverhangTol)
    for (const auto& c : concave_end_gaps(r, cg, cg.x0 - 1.0, sg.x0))
      gaps.push_back({c.x0, c.x1, c.y0, c.y1,
                      "overhang beyond " + patch_name(sup) + " (x < " + fmt_len(sg.x0) + "): no hinge, " + c.why});
  return s;
}

}  // namespace popup90::build
