// Step 2: outline trimming (SPEC §4.3): each non-base slab is intersected with the target at 90°,
// kept only if that keeps both hinges at least a nozzle long and the patch in one piece; else the
// patch keeps its rectangle and says why. After the relief (step 3), merge_sweeps lets a trimmed
// patch meet the target once.
#include <algorithm>

#include "build_state.hpp"
#include "popup90/base/error.hpp"

namespace popup90::build {

void trim(Build& b, csg::PatchSolid& s) {
  const ComponentGeometry& cg = b.k.component(s.ref.component);
  const bool vert = s.ref.kind == PatchKind::vertical;
  // The slab is trimmed without its lips (at 90° a lip lies elsewhere in the target than the
  // neighbour it overlaps when flat). The hinge webs keep the patch's full width and get the
  // lips instead: trimmed independently, two patches would meet along slivers of the target.
  csg::Slab bare = s.slab;
  bare.lip = {0, 0};
  const NodeP slab90 = csg::to_folded(s.ref.kind, s.pivot, csg::slab_node(bare));
  const NodeP cut = csg::intersect({slab90, csg::target_node()});
  const double dir = vert ? 1 : -1, yc = vert ? cg.Y_V : cg.Y_H;
  const Expr Tf0 = Expr::of(csg::T_f, -1.0);
  auto web = [&](Expr ya, Expr yb, const char* what) {
    return csg::box_node({cg.x0, cg.x1, dir > 0 ? ya : yb, dir > 0 ? yb : ya, Tf0, 0.0}, what);
  };
  std::vector<NodeP> web_boxes{
      web(yc - kEps * dir, Expr(yc) + (g_f + kEps) * dir, "concave hinge web, full width"),
      web(Expr(cg.Y_C) - (g_f * 0.5 + kEps) * dir, cg.Y_C + kEps * dir, "convex hinge web, full width")};
  // Where the target trims the body away, the web stands alone: with g_f below the nozzle it
  // would be a strip no nozzle can print, so it is widened to a nozzle on the patch's own side
  // (inside its body elsewhere: no change there). Both boxes stay, so any g_f set later is covered.
  if (const double n = b.d.print.nozzle; b.d.print.g_f < n) {
    web_boxes.push_back(web(yc - kEps * dir, yc + (n + kEps) * dir, "concave hinge web, at least a nozzle wide"));
    web_boxes.push_back(
        web(cg.Y_C - (n * 0.5 + kEps) * dir, cg.Y_C + kEps * dir, "convex hinge web, at least half a nozzle"));
  }
  const NodeP webs = csg::to_folded(s.ref.kind, s.pivot, csg::unite(web_boxes));
  b.prog.modules.push_back({trimming_module(s.ref),
                            "Outline trimming of " + patch_name(s.ref) +
                                ": its slab at 90° intersected with the target; hinge webs kept whole.",
                            csg::unite({cut, webs})});
  PatchState& st = b.patch[s.ref];
  st.slab90 = slab90, st.webs = webs;
  const NodeP flat = csg::to_flat(s.ref.kind, s.pivot, cut);
  const size_t pieces = b.geo->pieces(b.prog, flat).size();
  const PrintParams& p = b.d.print;
  std::string why;
  double concave_len = 0, convex_len = 0;
  if (pieces == 0) {
    why = "the target does not reach the slab";
  } else if (pieces > 1) {
    why = "trimming splits it into " + std::to_string(pieces) + " pieces";
  } else {
    // Hinge zones: the web layer next to the concave fold and at the convex fold.
    const PatchRef sup = vert ? cg.floor_support : cg.wall_support;
    const ComponentGeometry& sg = b.k.component(sup.component);
    auto zone = [&](double ya, double yb) {
      return b.geo->x_cover(b.prog, flat,
                            {{cg.x0 - 1, std::min(ya, yb), -p.T_f - kEps}, {cg.x1 + 1, std::max(ya, yb), kEps}});
    };
    double concave = 0, convex = 0, shortest = 1e9;
    for (auto [x0, x1] : zone(yc, yc + dir * p.g_f)) {
      const double l = std::min(x1, sg.x1) - std::max(x0, sg.x0);
      if (l > 0) concave = std::max(concave, l), shortest = std::min(shortest, l), concave_len += l;
    }
    for (auto [x0, x1] : zone(cg.Y_C, cg.Y_C - dir * p.g_f / 2)) convex = std::max(convex, x1 - x0);
    convex_len = convex;
    if (concave < p.nozzle)
      why = "its concave hinge would be " + fmt_len(concave) + " mm long (< nozzle " + fmt_len(p.nozzle) + ")";
    else if (shortest < p.nozzle)
      why = "a piece of its concave hinge would be " + fmt_len(shortest) + " mm long (< nozzle)";
    else if (convex < p.nozzle)
      why = "its convex hinge would be " + fmt_len(convex) + " mm long (< nozzle)";
  }
  st.trimmed = why.empty();
  (why.empty() ? b.notes.stats.trimmed : b.notes.stats.fallbacks)++;
  PatchNotes& pn = b.notes.patches[s.ref];
  pn.shape = why.empty() ? PatchNotes::Shape::trimmed : PatchNotes::Shape::fallback;
  pn.why = why;
  if (why.empty()) pn.hinge_concave = concave_len, pn.hinge_convex = convex_len;
  if (!why.empty()) {
    b.note("component " + std::to_string(cg.id) + ", " + to_string(s.ref.kind) + " patch: keeps its rectangle: " + why);
    s.doc += " Not trimmed (fallback to the rectangle): " + why + ".";
  } else {
    s.doc += " Trimmed by the target.";
  }
}

// A trimmed patch with relief meets the target once: its trimming becomes (slab ∪ sweep) ∩
// target plus the webs, not (slab ∩ target) ∪ (sweep ∩ target), whose union would run along
// shared pieces of the target's surface. The outline its ancestors cut then includes the relief
// too, which can reach past the trimmed slab where the target bulges (it would fuse with them
// in the flat print), and body and outline share one module that every engine evaluates once.
void merge_sweeps(Build& b) {
  for (const auto& s : b.prog.patches) {
    const auto st = b.patch.find(s.ref);
    if (st == b.patch.end() || !st->second.trimmed || !st->second.sweep) continue;
    const std::string name = trimming_module(s.ref);
    auto it = std::find_if(b.prog.modules.begin(), b.prog.modules.end(),
                           [&](const csg::Module& m) { return m.name == name; });
    const PatchState& t = st->second;
    csg::Module m = *it;
    m.doc = "Outline trimming of " + patch_name(s.ref) +
            " with its relief: its slab and sweep region at 90° intersected with the target; hinge webs kept whole.";
    m.body = csg::unite({csg::intersect({csg::unite({t.slab90, t.sweep}), csg::target_node()}), t.webs});
    b.prog.modules.erase(it);
    b.prog.modules.push_back(std::move(m));  // after the sweep module it calls
  }
}

}  // namespace popup90::build
