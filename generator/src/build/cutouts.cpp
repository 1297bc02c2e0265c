// Step 5: a patch's body: its slab (or its trimming, or slab ∪ relief, laid flat) minus its own
// gaps (overhangs, folds whose support is trimmed away) and the cut-outs of its descendants: each
// one's outline (trimmed patches projected flat, holes filled) offset by g within its footprint
// band, or for planar components the footprint widened by g in x.
#include <algorithm>

#include "build_state.hpp"
#include "popup90/base/error.hpp"

namespace popup90::build {

namespace {

bool contains(const Rect& outer, const Rect& inner) {
  return inner.x0 >= outer.x0 && inner.x1 <= outer.x1 && inner.y0 >= outer.y0 && inner.y1 <= outer.y1;
}

// Flat solids whose outline component `id` cuts out of its ancestors (empty: both patches are
// rectangles, so the footprint is cut): trimmed patches with their folds' whole width.
const std::vector<NodeP>& outline_of(Build& b, int id) {
  if (auto it = b.outline.find(id); it != b.outline.end()) return it->second;
  std::vector<NodeP> parts;
  bool any_trim = false;
  for (const auto& s : b.prog.patches) {
    if (s.ref.component != id) continue;
    const bool t = b.trimmed(s.ref);
    any_trim |= t;
    parts.push_back(t ? csg::unite({csg::to_flat(s.ref.kind, s.pivot, csg::call(trimming_module(s.ref))),
                                    b.patch[s.ref].hinge_zones})
                      : csg::slab_node(s.slab));
  }
  if (!any_trim) parts.clear();
  return b.outline[id] = parts;
}

// Where the patch a concave fold is hinged to is trimmed away along the fold, the patch's end
// would meet whatever lies beyond (an ancestor's material): cut a full-thickness strip g long
// there, as for an overhang past the support's rectangle.
std::vector<csg::Cut> unsupported_cuts(Build& b, PatchRef r) {
  std::vector<csg::Cut> out;
  if (!b.has_target || r.component == 0) return out;
  const ComponentGeometry& cg = b.k.component(r.component);
  const bool vert = r.kind == PatchKind::vertical;
  const PatchRef sup = vert ? cg.floor_support : cg.wall_support;
  if (sup.component == 0) return out;
  if (!b.trimmed(sup)) return out;
  const ComponentGeometry& sg = b.k.component(sup.component);
  const double yc = vert ? cg.Y_V : cg.Y_H, lo = std::max(cg.x0, sg.x0), hi = std::min(cg.x1, sg.x1);
  if (hi <= lo) return out;
  // Where the support's trimmed slab reaches deeper than the web along the fold, on its side
  // (vertical patches run toward +y), at every value of the ranges: in 2D, from where the target
  // leaves a hole at that depth (computed once per support: a corefinement per child was a good
  // part of bunny00's build).
  const double ya = vert ? yc - 0.1 : yc + kEps, yb = vert ? yc - kEps : yc + 0.1;
  auto& deep = b.patch[sup].deep;
  if (!deep) {
    const double d = below_webs(b.prog.ranges);
    deep = unfilled(b, *b.solid(sup), d - 0.01, d);
  }
  const auto cover = x_clear_in_strip(*deep, lo, hi, ya, yb);
  double x = lo;
  auto gap = [&](double x0, double x1) {
    if (x1 - x0 <= kOverhangTol) return;
    // Past the web's lip too: with the slab trimmed away there, a lip left over would be a flap.
    // A gap reaching an end of the fold runs past it (beyond: the patch's end, or its overhang
    // gap), so no face of it meets one of the overhang's (native rounding left a flat sliver).
    const double a = x0 <= lo + 1e-5 ? lo - 1 : x0, e = x1 >= hi - 1e-5 ? hi + 1 : x1;  // (2D: 1e-6 grid)
    for (const auto& c : concave_end_gaps(r, cg, a, e))
      out.push_back({c.x0, c.x1, c.y0, c.y1,
                     "no support under the concave fold (" + patch_name(sup) + " is not deeper than the web at x [" +
                         fmt_len(x0) + ", " + fmt_len(x1) + "]): no hinge, " + c.why});
  };
  for (const auto& [x0, x1] : cover) {
    gap(x, std::min(x0, hi));
    x = std::max(x, x1);
  }
  gap(x, hi);
  return out;
}

// A rectangle's convex half-web where its trimmed partner keeps no web (its body is trimmed away
// there, or meets too short a piece of web): with nothing beyond it, it would hang as a flap.
std::vector<csg::Cut> partner_cuts(Build& b, PatchRef r) {
  std::vector<csg::Cut> out;
  if (!b.has_target || r.component == 0 || b.trimmed(r)) return out;
  const bool vert = r.kind == PatchKind::vertical;
  const PatchRef other{r.component, vert ? PatchKind::horizontal : PatchKind::vertical};
  if (!b.trimmed(other)) return out;
  const ComponentGeometry& cg = b.k.component(r.component);
  // Vertical patches end at the convex fold going toward +y, horizontal ones toward -y.
  const Expr y0 = vert ? Expr(cg.Y_C) - g_f * 0.5 - kBlock : Expr(cg.Y_C - 1.0);
  const Expr y1 = vert ? Expr(cg.Y_C + 1.0) : Expr(cg.Y_C) + g_f * 0.5 + kBlock;
  double x = cg.x0 - 1;  // past the slab's ends, so no face of the cut lies on one of the slab
  auto gap = [&](double x0, double x1) {
    if (std::min(x1, cg.x1) - std::max(x0, cg.x0) > kOverhangTol)
      out.push_back({x0, x1, y0, y1,
                     "no convex hinge here (" + patch_name(other) + " is trimmed away at x [" + fmt_len(x0) + ", " +
                         fmt_len(x1) + "]): its half of the web cut, so no flap of it is left"});
  };
  for (const auto& [x0, x1] : b.patch[other].convex_web) gap(x, x0), x = std::max(x, x1);
  gap(x, cg.x1 + 1);
  return out;
}

}  // namespace

void assemble(Build& b, csg::PatchSolid& s, bool final) {
  const Rect fr = b.k.flat_rect(s.ref);
  const double margin = b.d.print.g + 1.0, top = b.has_target ? b.top : 1.0;
  std::vector<NodeP> parts;
  const bool trimmed = b.trimmed(s.ref);
  const auto st = b.patch.find(s.ref);
  const NodeP relief = st == b.patch.end() ? nullptr : st->second.relief;
  // Trimmed slab and relief are made at 90° and laid flat together; a rectangle slab is flat
  // already. The trimming of a patch with relief includes its sweep (see merge_sweeps).
  const NodeP at90 = trimmed ? csg::call(trimming_module(s.ref)) : relief;
  if (!at90) {
    parts.push_back(csg::slab_node(s.slab));
  } else {
    const NodeP laid = csg::to_flat(s.ref.kind, s.pivot, at90);
    parts.push_back(trimmed ? laid : csg::unite({csg::slab_node(s.slab), laid}));
  }
  for (const auto& c : b.patch[s.ref].gaps) parts.push_back(csg::cut_node(c, top));
  for (const auto& c : unsupported_cuts(b, s.ref)) parts.push_back(csg::cut_node(c, b.top));
  for (const auto& c : partner_cuts(b, s.ref)) parts.push_back(csg::cut_node(c, b.top));
  // Cut-outs of descendants overlapping this patch in the flat state.
  std::vector<Rect> made;
  for (const auto& dg : b.k.components()) {
    if (dg.id == 0 || !b.k.is_ancestor(s.ref.component, dg.id)) continue;
    const Rect f = b.k.footprint(dg.id);
    const double ylo = std::max(f.y0, fr.y0), yhi = std::min(f.y1, fr.y1);
    if (yhi - ylo <= 1e-9 || f.x1 + margin <= fr.x0 || f.x0 - margin >= fr.x1) continue;
    const csg::Cut band{Expr(f.x0) - g, Expr(f.x1) + g, f.y0, f.y1, ""};
    const auto& outline = b.has_target ? outline_of(b, dg.id) : std::vector<NodeP>{};
    if (!outline.empty()) {
      // Holes of the grown outline are filled: ancestor material inside a ring would float.
      // One node per component, shared by all its ancestors: the engine evaluates it once.
      NodeP& cut = b.outline_cut[dg.id];
      if (!cut) {
        // Inlets of the outline an ancestor's material narrower than the nozzle could fill at some
        // value of the ranges are closed (a flat back parallel to a hinge zone: 0.1 mm of wall at
        // g = g_f = 0.4 between the two, none at 0.5): those narrower than a nozzle with its
        // offsets by g at their largest, the hinge zones' and sweeps' motion with g_f, and 0.2 mm
        // for T's (decided at this file's values: cut from the ancestor at every value, grown by
        // g.lo into the outline, as its parts move apart where T or g_f changes them).
        const ParamRanges& r = b.prog.ranges;
        const double inlet = b.d.print.nozzle + 2 * r.g.hi + (r.g_f.hi - r.g_f.lo) + 0.2;
        std::vector<Ring> fill =
            b.geo->outline_inlets(b.prog, csg::outline_cut(band, outline, b.top, ""), inlet, r.g.lo);
        const bool inlets = !fill.empty();
        // Grown into the ring (which is cut anyway) by 0.02 mm, as another engine's offset of the
        // same outline differs by its rounding, and by as much as the hole grows where g is smaller.
        const NodeP trial = csg::outline_cut(band, outline, b.top, "", fill);
        auto holes_at = [&](const PrintParams& q) {
          return b.geo->at(q).outline_holes(b.prog, trial, 0.02 + (q.g - r.g.lo));
        };
        const std::vector<Ring> holes = holes_at(b.d.print);
        fill.insert(fill.end(), holes.begin(), holes.end());
        // The hole moves with T and g_f too (they change the trimmed patches' outline: by 2 mm
        // where the target meets a patch at a shallow angle): the holes at the corners of the
        // ranges are filled as well (the outline does not depend on T_f; g is in the growth).
        if (!holes.empty()) {
          for (const PrintParams& q : range_corners(b.d.print, r)) {
            const auto more = holes_at(q);
            fill.insert(fill.end(), more.begin(), more.end());
          }
        }
        if (inlets || !holes.empty()) fill = filled_union(fill);
        cut = csg::outline_cut(
            band, outline, b.top,
            "cut-out of component " + std::to_string(dg.id) + ": its outline offset by g" +
                (inlets ? ", inlets narrower than " + fmt_len(inlet) + " mm closed" : "") +
                (holes.empty() ? "" : ", holes filled (decided at this file's values and the ranges' corners)"),
            fill);
      }
      parts.push_back(cut);
      continue;
    }
    if (std::any_of(made.begin(), made.end(), [&](const Rect& m) { return contains(m, f); })) continue;
    made.push_back(f);
    csg::Cut c = band;
    c.why = "cut-out of component " + std::to_string(dg.id) + " (footprint widened by g in x)";
    parts.push_back(csg::cut_node(c, top));
  }
  s.body = parts.size() == 1 ? parts[0] : csg::subtract(parts);
  if (b.has_target && final) remove_islands(b, s);
}

}  // namespace popup90::build
