// Step 3: spatial segmentation and relief (paper Eq. 3–4, the prototype's order and blocks), in
// the 90° frame: each patch's sweep region minus the blocks of the components before it (front to
// back for vertical patches, top to bottom for horizontal ones), intersected with the target.
#include <algorithm>

#include "build_state.hpp"

namespace popup90::build {

namespace {

void add_relief(Build& b, PatchRef r, const csg::Box& region, const std::vector<NodeP>& blocks,
                const std::string& what) {
  const PrintParams& p = b.d.print;
  if (region.z1.eval(p) <= region.z0.eval(p) || region.y1.eval(p) <= region.y0.eval(p)) return;
  std::vector<NodeP> parts{csg::box_node(region, what)};
  parts.insert(parts.end(), blocks.begin(), blocks.end());
  const std::string name = relief_module(r), sweep = sweep_module(r);
  b.prog.modules.push_back({sweep,
                            "Sweep region of " + patch_name(r) + " minus the blocks of the components before it.",
                            parts.size() == 1 ? parts[0] : csg::subtract(parts)});
  b.prog.modules.push_back({name, "Relief of " + patch_name(r) + ": its sweep region within the target.",
                            csg::intersect({csg::call(sweep), csg::target_node()})});
  const NodeP relief = csg::call(name);
  if (b.geo->pieces(b.prog, relief).empty()) {
    b.prog.modules.resize(b.prog.modules.size() - 2);
    return;
  }
  const double volume = b.geo->volume(b.prog, relief);
  b.notes.stats.relief_volume += volume;
  b.notes.patches[r].relief_volume = volume;
  PatchState& st = b.patch[r];
  st.relief = relief;
  st.sweep = csg::call(sweep);
}

}  // namespace

void segment(Build& b) {
  const double H = b.d.base.height, D = b.d.base.depth;
  std::vector<const ComponentGeometry*> cs;
  for (const auto& c : b.k.components())
    if (c.id != 0) cs.push_back(&c);
  // V pass: vertical planes front to back (most negative y first); H pass: top to bottom.
  auto vorder = cs, horder = cs;
  std::stable_sort(vorder.begin(), vorder.end(), [](auto a, auto b) { return a->vfold.origin.y < b->vfold.origin.y; });
  std::stable_sort(horder.begin(), horder.end(), [](auto a, auto b) { return a->hfold.origin.z > b->hfold.origin.z; });
  std::vector<NodeP> blocks;
  for (const ComponentGeometry* c : vorder) {
    const double zv = c->vfold.origin.z, zc = c->hfold.origin.z, yv = c->vfold.origin.y;
    const csg::Box region{c->x0, c->x1, -D - 1, yv + kEps, Expr(zv) + g_f, Expr(zc) - g_f * 0.5};
    add_relief(b, {c->id, PatchKind::vertical}, region, blocks, "sweep of the vertical patch toward the front");
    blocks.push_back(
        csg::box_node({Expr(c->x0 - kBlock) - g, Expr(c->x1 + kBlock) + g, -D - 1, kEps, -kEps, zc + kBlock},
                      "block of component " + std::to_string(c->id) + ": under its convex fold"));
  }
  blocks.clear();
  for (const ComponentGeometry* c : horder) {
    const double zh = c->hfold.origin.z, yh = c->hfold.origin.y, zv = c->vfold.origin.z, yv = c->vfold.origin.y;
    const csg::Box region{c->x0, c->x1, Expr(yh - c->b) + g_f * 0.5, Expr(yh) - g_f, zh - kEps, H + 1};
    add_relief(b, {c->id, PatchKind::horizontal}, region, blocks, "sweep of the horizontal patch upward");
    // Blocks reach kBlock past their nominal faces, so a patch's relief (which starts kEps inside
    // its slab) leaves no sliver under a component standing on it, and no relief face lies in
    // the plane of a cut-out's band.
    blocks.push_back(
        csg::box_node({Expr(c->x0 - kBlock) - g, Expr(c->x1 + kBlock) + g, -D - 1, kEps, zv - kBlock, H + 1},
                      "block of component " + std::to_string(c->id) + ": above its vertical fold"));
    blocks.push_back(
        csg::box_node({Expr(c->x0 - kBlock) - g, Expr(c->x1 + kBlock) + g, yv - kBlock, kEps, -kEps, H + 1},
                      "block of component " + std::to_string(c->id) + ": behind its vertical patch"));
  }
}

}  // namespace popup90::build
