// Step 2: outline trimming (SPEC §4.3): each non-base slab is intersected with the target at 90°,
// kept only if that keeps both hinges at least a nozzle long and the patch in one piece; else the
// patch keeps its rectangle and says why. A hinge web is kept only where the bodies on both sides
// meet it (at every value of the ranges): elsewhere it would hang as a flap. After the relief
// (step 3), merge_sweeps lets a trimmed patch meet the target once.
#include <algorithm>
#include <cmath>

#include "build_state.hpp"
#include "popup90/base/error.hpp"
#include "popup90/geom/projection.hpp"

namespace popup90::build {

namespace {

using Intervals = std::vector<csg::Interval>;

Intervals intersect(const Intervals& a, const Intervals& b) {
  Intervals out;
  for (size_t i = 0, j = 0; i < a.size() && j < b.size();) {
    const double lo = std::max(a[i].first, b[j].first), hi = std::min(a[i].second, b[j].second);
    if (hi > lo) out.emplace_back(lo, hi);
    (a[i].second < b[j].second ? i : j)++;
  }
  return out;
}

double total(const Intervals& v) {
  double t = 0;
  for (auto [a, b] : v) t += b - a;
  return t;
}

double longest(const Intervals& v) {
  double l = 0;
  for (auto [a, b] : v) l = std::max(l, b - a);
  return l;
}

// The pieces whose part within `within` is at least `n` long (a shorter web prints no hinge).
Intervals at_least(const Intervals& v, double n, const csg::Interval& within) {
  Intervals out;
  for (const auto& i : v)
    if (std::min(i.second, within.second) - std::max(i.first, within.first) >= n) out.push_back(i);
  return out;
}

// What trimming would leave of one patch: why it does not hold ("": it does), and the x intervals
// where its body meets each of its webs.
struct Candidate {
  std::string why;
  NodeP cut;  // its slab at 90° ∩ the target
  Intervals concave, convex;
};

Candidate try_trim(Build& b, const csg::PatchSolid& s, const NodeP& slab90) {
  const ComponentGeometry& cg = b.k.component(s.ref.component);
  const bool vert = s.ref.kind == PatchKind::vertical;
  Candidate c;
  c.cut = csg::intersect({slab90, csg::target_node()});
  const NodeP flat = csg::to_flat(s.ref.kind, s.pivot, c.cut);
  const size_t pieces = b.geo->pieces(b.prog, flat).size();
  if (pieces == 0) return c.why = "the target does not reach the slab", c;
  if (pieces > 1) return c.why = "trimming splits it into " + std::to_string(pieces) + " pieces", c;
  // A web must meet body deeper than itself: where the target fills the slab at every depth
  // from just past the thinnest web's bottom to just past the thickest one's (a layer of the
  // slab's region, the same at every T and g_f: taken from the target, not from the slab, whose
  // gaps hold webs only; every depth, as past a convex fold the 45° bevel is only as deep as
  // its distance from the fold). A web is kept where the layer has no hole in the strip beyond
  // it at any g_f of the ranges, so no value leaves a web without body beside it.
  const ParamRanges& r = b.prog.ranges;
  const double yc = vert ? cg.Y_V : cg.Y_H;
  constexpr double kMeet = 0.1;  // how far past the gap the body must reach (mm)
  const auto thin = unfilled(b, s, r.T_f.lo + 0.02, below_webs(r));
  auto cover = [&](double ya, double yb) {
    Intervals v = x_clear_in_strip(thin, cg.x0, cg.x1, std::min(ya, yb), std::max(ya, yb));
    // The shadow is on a 1e-6 mm grid: a web reaching the slab's end ends where the slab does.
    for (auto& [a, e] : v) {
      if (std::abs(a - cg.x0) < 1e-5) a = cg.x0;
      if (std::abs(e - cg.x1) < 1e-5) e = cg.x1;
    }
    return v;
  };
  // Vertical patches run toward +y from their concave fold, horizontal ones toward -y.
  const double dir = vert ? 1 : -1;
  c.concave = cover(yc + dir * r.g_f.lo, yc + dir * (r.g_f.hi + kMeet));
  // Past the convex gap the 45° bevel is thinner than the web as far as T_f from the fold.
  c.convex = cover(cg.Y_C - dir * r.g_f.lo / 2, cg.Y_C - dir * (std::max(r.g_f.hi / 2, r.T_f.hi) + kMeet));
  const PatchRef sup = vert ? cg.floor_support : cg.wall_support;
  const ComponentGeometry& sg = b.k.component(sup.component);
  const double n = b.d.print.nozzle;
  const double concave = longest(intersect(c.concave, {{sg.x0, sg.x1}}));
  c.concave = at_least(c.concave, n, {sg.x0, sg.x1});
  if (c.concave.empty())
    c.why = "its concave hinge would be " + fmt_len(concave) + " mm long (< nozzle " + fmt_len(n) + ")";
  return c;
}

}  // namespace

double below_webs(const ParamRanges& r) { return std::min(r.T_f.hi + 0.05, (r.T_f.hi + r.T.lo) / 2); }

std::vector<Ring> unfilled(Build& b, const csg::PatchSolid& s, double d0, double d1) {
  const ComponentGeometry& cg = b.k.component(s.ref.component);
  const double yc = s.ref.kind == PatchKind::vertical ? cg.Y_V : cg.Y_H;
  const NodeP layer = csg::to_folded(
      s.ref.kind, s.pivot, csg::box_node({cg.x0, cg.x1, std::min(yc, cg.Y_C), std::max(yc, cg.Y_C), -d1, -d0}));
  return b.geo->shadow(b.prog, csg::to_flat(s.ref.kind, s.pivot, csg::subtract({layer, csg::target_node()})));
}

namespace {

// A trimming at 90°: what of the target it keeps (`in_target`) with its hinge webs, and no web
// layer in its gaps where it has no web.
NodeP trimming(const PatchState& st, const NodeP& in_target) {
  return csg::unite({st.bare ? csg::subtract({in_target, st.bare}) : in_target, st.webs});
}

}  // namespace

void trim(Build& b, csg::PatchSolid& vs, csg::PatchSolid& hs) {
  const ComponentGeometry& cg = b.k.component(vs.ref.component);
  const double n = b.d.print.nozzle;
  csg::PatchSolid* both[2] = {&vs, &hs};
  NodeP slab90[2];
  Candidate c[2];
  for (int i = 0; i < 2; ++i) {
    // The slab is trimmed without its lips (at 90° a lip lies elsewhere in the target than the
    // neighbour it overlaps when flat); its webs get them instead.
    csg::Slab bare = both[i]->slab;
    bare.lip = {0, 0};
    slab90[i] = csg::to_folded(both[i]->ref.kind, both[i]->pivot, csg::slab_node(bare));
    c[i] = try_trim(b, *both[i], slab90[i]);
  }
  // The convex web joins both patches: where both are trimmed, it is kept only where both bodies
  // meet it; a patch that cannot keep a nozzle of it this way falls back (the one with less of its
  // own), which leaves the other its own.
  Intervals convex[2];
  const csg::Interval whole{cg.x0, cg.x1};
  auto joint = [&](int i) { return c[1 - i].why.empty() ? intersect(c[i].convex, c[1 - i].convex) : c[i].convex; };
  if (c[0].why.empty() && c[1].why.empty() && at_least(joint(0), n, whole).empty()) {
    const int worse = longest(c[0].convex) < longest(c[1].convex) ? 0 : 1;
    c[worse].why = "its convex hinge would be " + fmt_len(longest(joint(worse))) + " mm long where the trimmed " +
                   to_string(both[1 - worse]->ref.kind) + " patch meets it (< nozzle)";
  }
  for (int i = 0; i < 2; ++i)
    if (c[i].why.empty()) {
      convex[i] = at_least(joint(i), n, whole);
      if (convex[i].empty())
        c[i].why = "its convex hinge would be " + fmt_len(longest(joint(i))) + " mm long (< nozzle)";
    }
  for (int i = 0; i < 2; ++i) {
    csg::PatchSolid& s = *both[i];
    const bool vert = s.ref.kind == PatchKind::vertical;
    const double dir = vert ? 1 : -1, yc = vert ? cg.Y_V : cg.Y_H;
    const std::string& why = c[i].why;
    const Expr Tf0 = Expr::of(csg::T_f, -1.0);
    std::vector<NodeP> webs, zones, bare;
    // A web box over each interval; its gap's web layer (the slab's, trimmed by the target) is cut
    // away outside them, into the body by kBlock, where no web is: it would be a flap.
    auto web = [&](const Intervals& at, Expr ya, Expr yb, Expr ca, Expr cb, const char* what) {
      auto box = [&](double x0, double x1, Expr y0, Expr y1, Expr z0, Expr z1, const char* why) {
        return csg::box_node({x0, x1, dir > 0 ? y0 : y1, dir > 0 ? y1 : y0, z0, z1}, why);
      };
      double x = cg.x0 - 1;
      for (auto [x0, x1] : at) {
        webs.push_back(box(x0, x1, ya, yb, Tf0, 0.0, what));
        if (x0 > cg.x0) bare.push_back(box(x, x0, ca, cb, -b.top, b.top, "no web here: its gap left empty"));
        x = x1;
      }
      if (x < cg.x1) bare.push_back(box(x, cg.x1 + 1, ca, cb, -b.top, b.top, "no web here: its gap left empty"));
      zones.push_back(box(cg.x0, cg.x1, ya, yb, Tf0, 0.0, ""));
    };
    // A fallback's trimming is used by nothing: its webs do not matter.
    web(why.empty() ? c[i].concave : Intervals{whole}, yc - kEps * dir, Expr(yc) + (g_f + kEps) * dir, yc - dir,
        Expr(yc) + (g_f + kBlock) * dir, "concave hinge web, where its body meets it");
    web(why.empty() ? convex[i] : Intervals{whole}, Expr(cg.Y_C) - (g_f * 0.5 + kEps) * dir, cg.Y_C + kEps * dir,
        Expr(cg.Y_C) - (g_f * 0.5 + kBlock) * dir, cg.Y_C + dir, "convex hinge web, where both bodies meet it");
    PatchState& st = b.patch[s.ref];
    st.webs = csg::to_folded(s.ref.kind, s.pivot, csg::unite(webs));
    st.bare = bare.empty() ? nullptr : csg::to_folded(s.ref.kind, s.pivot, csg::unite(bare));
    // The ancestors' cut-out still clears the folds' whole width: their material stays out of the
    // hinge gaps, which hold a web or nothing (what the printability check measures).
    st.hinge_zones = csg::unite(zones);
    b.prog.modules.push_back({trimming_module(s.ref),
                              "Outline trimming of " + patch_name(s.ref) +
                                  ": its slab at 90° intersected with the target, with its hinge webs where its "
                                  "body meets them.",
                              trimming(st, c[i].cut)});
    st.slab90 = slab90[i];
    st.trimmed = why.empty();
    (why.empty() ? b.notes.stats.trimmed : b.notes.stats.fallbacks)++;
    PatchNotes& pn = b.notes.patches[s.ref];
    pn.shape = why.empty() ? PatchNotes::Shape::trimmed : PatchNotes::Shape::fallback;
    pn.why = why;
    if (why.empty()) {
      const PatchRef sup = vert ? cg.floor_support : cg.wall_support;
      const ComponentGeometry& sg = b.k.component(sup.component);
      st.convex_web = convex[i];
      pn.hinge_concave = total(intersect(c[i].concave, {{sg.x0, sg.x1}})), pn.hinge_convex = total(convex[i]);
      s.doc += " Trimmed by the target.";
    } else {
      b.note("component " + std::to_string(cg.id) + ", " + to_string(s.ref.kind) +
             " patch: keeps its rectangle: " + why);
      s.doc += " Not trimmed (fallback to the rectangle): " + why + ".";
    }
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
            " with its relief: its slab and sweep region at 90° intersected with the target, with its hinge webs where "
            "its body meets them.";
    m.body = trimming(t, csg::intersect({csg::unite({t.slab90, t.sweep}), csg::target_node()}));
    b.prog.modules.erase(it);
    b.prog.modules.push_back(std::move(m));  // after the sweep module it calls
  }
}

}  // namespace popup90::build
