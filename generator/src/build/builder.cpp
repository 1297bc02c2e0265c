// The geometry of paper §5 (prototype analysis §3), as a CSG tree:
//  - every patch is a slab of thickness T with a T_f web on top over its hinge gaps (g_f on the
//    child side of concave folds, g_f/2 each side of convex folds, centred on the base fold) and
//    the 45° bevel at convex folds;
//  - with a target: each non-base slab is trimmed by the target at 90° (slab ∩ target), unless
//    that would lose a hinge or split the patch (then it keeps its rectangle, and says so);
//  - relief: the patch's sweep region minus the blocks of the components before it (front to back
//    for vertical patches, top to bottom for horizontal ones), intersected with the target;
//  - every component's outline (trimmed patches projected flat, holes filled) offset by g is cut out
//    of each ancestor patch it overlaps, within its footprint band (never across its own hinges);
//    planar components cut their footprint widened by g in x;
//  - where a component overhangs the patch its concave fold is hinged to, a full-thickness strip
//    g long is cut at that end so it does not fuse with unrelated material beyond;
//  - pieces of a patch not connected to its concave hinge (islands) are removed.
#include "popup90/build/builder.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <tuple>

#include "popup90/base/error.hpp"
#include "popup90/csg/geometry.hpp"
#include "popup90/geom/projection.hpp"

namespace popup90 {

namespace {

using csg::Expr;
using csg::NodeP;
constexpr double kOverhangTol = 0.01;  // overhangs below this (interactive-drag residue) hang over a gap anyway
constexpr double kEps = csg::kLip;     // overlaps that keep unions manifold (corefinement does not fuse touching faces)
constexpr double kBlock = 2 * kEps;    // block margins: different from kEps so no two faces coincide

std::string short_name(PatchRef r) {
  return r.component == 0 ? (r.kind == PatchKind::vertical ? "wall" : "floor")
                          : std::to_string(r.component) + "_" + to_string(r.kind);
}

bool contains(const Rect& outer, const Rect& inner) {
  return inner.x0 >= outer.x0 && inner.x1 <= outer.x1 && inner.y0 >= outer.y0 && inner.y1 <= outer.y1;
}

class Builder {
 public:
  Builder(const Design& d, const Kinematics& k, const Mesh* target, csg::Geometry* geometry)
      : d_(d), k_(k), target_(target), geo_(geometry) {
    prog_.name = d.name;
    prog_.defaults = d.print;
    prog_.card = k.card();
    if (target) prog_.target_file = d.name + ".target.stl";
    top_ = std::max(d.base.height, d.base.depth) + 1.0;
  }

  std::function<void(const std::string&)> progress;

  csg::Program run() {
    std::vector<PatchRef> refs{{0, PatchKind::vertical}, {0, PatchKind::horizontal}};
    for (const auto& c : d_.components)
      refs.push_back({c.id, PatchKind::vertical}), refs.push_back({c.id, PatchKind::horizontal});
    for (const PatchRef& r : refs) prog_.patches.push_back(base_solid(r));
    prog_.stats.patches = static_cast<int>(refs.size()) - 2;
    if (target_) {
      std::vector<std::pair<double, double>> ranges;
      for (const auto& c : k_.components())
        if (c.id != 0) ranges.emplace_back(c.x0, c.x1);
      geo_->plan_target(ranges);
      for (size_t i = 2; i < prog_.patches.size(); ++i) {
        tell("trimming patch " + std::to_string(i - 1) + " of " + std::to_string(prog_.patches.size() - 2));
        trim(prog_.patches[i]);
      }
      tell("segmenting the space");
      segment();
      merge_sweeps();
      // A trimmed patch that its children's cut-outs split (a piece hinged only at the convex
      // fold) would break the mechanism: it keeps its rectangle instead, as the prototype's
      // second pass does. A fallback changes outlines, so repeat until nothing changes.
      for (bool changed = true; changed;) {
        changed = false;
        for (auto& s : prog_.patches) {
          if (s.ref.component == 0 || !trimmed_[s.module]) continue;
          csg::PatchSolid trial = s;
          assemble(trial, false);
          const std::string why = split_reason(trial);
          if (why.empty()) s.body = trial.body;  // final unless a later fallback changes an outline
          if (!why.empty()) {
            trimmed_[s.module] = false;
            prog_.stats.trimmed--, prog_.stats.fallbacks++;
            s.shape = csg::PatchSolid::Shape::fallback;
            s.why = why;
            note("component " + std::to_string(s.ref.component) + ", " + to_string(s.ref.kind) +
                 " patch: keeps its rectangle: " + why);
            s.doc += " Not trimmed after all (fallback to the rectangle): " + why + ".";
            outline_.clear();
            outline_cut_.clear();
            changed = true;
          }
        }
      }
    }
    for (size_t i = 0; i < prog_.patches.size(); ++i) {
      tell("assembling patch " + std::to_string(i + 1) + " of " + std::to_string(prog_.patches.size()));
      csg::PatchSolid& s = prog_.patches[i];
      // Trimmed patches were assembled by the last pass above (nothing changed since).
      if (s.ref.component != 0 && trimmed_[s.module] && s.body)
        remove_islands(s);
      else
        assemble(s, true);
    }
    // Trimmings of patches that fell back are used by nothing, nor is the relief of a trimmed
    // patch (its trimming holds its sweep).
    std::erase_if(prog_.modules, [&](const csg::Module& m) {
      if (m.name.rfind("trimmed_", 0) == 0) return !trimmed_["patch_" + m.name.substr(8)];
      if (m.name.rfind("relief_", 0) == 0) return trimmed_["patch_" + m.name.substr(7)];
      return false;
    });
    return std::move(prog_);
  }

 private:
  const Design& d_;
  const Kinematics& k_;
  const Mesh* target_;
  csg::Geometry* geo_;  // answers the decisions (with a target)
  csg::Program prog_;
  double top_ = 1;
  std::map<std::string, bool> trimmed_;  // module name -> trimmed (else rectangle)
  std::map<std::string, NodeP> relief_;  // patch module -> relief node (90° frame)
  std::map<std::string, NodeP> sweep_;   // patch module -> its relief region before the target
  struct Trim {
    NodeP slab90, webs;  // bare slab and hinge webs, 90° frame
  };
  std::map<std::string, Trim> trim_;                 // patch module -> what its trimming is made of
  std::map<int, std::vector<NodeP>> outline_;        // component -> its flat solids for outline cuts
  std::map<int, NodeP> outline_cut_;                 // component -> its outline cut-out (with filled holes)
  std::map<std::string, std::vector<Ring>> shadow_;  // trimmed patch module -> its flat shadow

  const Expr g = Expr::of(csg::g), g_f = Expr::of(csg::g_f);

  void note(const std::string& s) { prog_.notes.push_back(s); }
  void tell(const std::string& s) const {
    if (progress) progress(s);
  }

  // Slab, documentation and overhang strips: everything a patch has without a target.
  csg::PatchSolid base_solid(PatchRef r) {
    const ComponentGeometry& cg = k_.component(r.component);
    const Rect fr = k_.flat_rect(r);
    csg::PatchSolid s;
    s.ref = r;
    s.pivot = k_.pivot(r);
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
    const ComponentGeometry& sg = k_.component(sup.component);
    // Past the web's lip as well (g ≥ g_f covers the web), so no flap of it is left.
    const Expr y0 = vert ? Expr(yc - 1.0) : Expr(yc - kBlock) - g, y1 = vert ? Expr(yc + kBlock) + g : Expr(yc + 1.0);
    if (cg.x1 - sg.x1 > kOverhangTol)
      s.cuts.push_back({sg.x1, cg.x1 + 1.0, y0, y1,
                        "overhang beyond " + patch_name(sup) + " (x > " + fmt_len(sg.x1) + "): no hinge, gap g"});
    if (sg.x0 - cg.x0 > kOverhangTol)
      s.cuts.push_back({cg.x0 - 1.0, sg.x0, y0, y1,
                        "overhang beyond " + patch_name(sup) + " (x < " + fmt_len(sg.x0) + "): no hinge, gap g"});
    return s;
  }

  // Outline trimming (SPEC §4.3): slab ∩ target at 90°, kept only if it keeps both hinges and
  // stays in one piece.
  void trim(csg::PatchSolid& s) {
    const ComponentGeometry& cg = k_.component(s.ref.component);
    const bool vert = s.ref.kind == PatchKind::vertical;
    const std::string name = "trimmed_" + short_name(s.ref);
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
    if (const double n = d_.print.nozzle; d_.print.g_f < n) {
      web_boxes.push_back(web(yc - kEps * dir, yc + (n + kEps) * dir, "concave hinge web, at least a nozzle wide"));
      web_boxes.push_back(
          web(cg.Y_C - (n * 0.5 + kEps) * dir, cg.Y_C + kEps * dir, "convex hinge web, at least half a nozzle"));
    }
    const NodeP webs = csg::to_folded(s.ref.kind, s.pivot, csg::unite(web_boxes));
    prog_.modules.push_back({name,
                             "Outline trimming of " + patch_name(s.ref) +
                                 ": its slab at 90° intersected with the target; hinge webs kept whole.",
                             csg::unite({cut, webs})});
    trim_[s.module] = {slab90, webs};
    const NodeP flat = csg::to_flat(s.ref.kind, s.pivot, cut);
    const size_t pieces = geo_->pieces(prog_, flat).size();
    const PrintParams& p = d_.print;
    std::string why;
    double concave_len = 0, convex_len = 0;
    if (pieces == 0) {
      why = "the target does not reach the slab";
    } else if (const size_t n = pieces; n > 1) {
      why = "trimming splits it into " + std::to_string(n) + " pieces";
    } else {
      // Hinge zones: the web layer next to the concave fold and at the convex fold.
      const PatchRef sup = vert ? cg.floor_support : cg.wall_support;
      const ComponentGeometry& sg = k_.component(sup.component);
      auto zone = [&](double ya, double yb) {
        return geo_->x_cover(prog_, flat,
                             {{cg.x0 - 1, std::min(ya, yb), -p.T_f - kEps}, {cg.x1 + 1, std::max(ya, yb), kEps}});
      };
      double concave = 0, convex = 0, shortest = 1e9;
      concave_len = 0;
      for (auto [a, b] : zone(yc, yc + dir * p.g_f)) {
        const double l = std::min(b, sg.x1) - std::max(a, sg.x0);
        if (l > 0) concave = std::max(concave, l), shortest = std::min(shortest, l), concave_len += l;
      }
      for (auto [a, b] : zone(cg.Y_C, cg.Y_C - dir * p.g_f / 2)) convex = std::max(convex, b - a);
      convex_len = convex;
      if (concave < p.nozzle)
        why = "its concave hinge would be " + fmt_len(concave) + " mm long (< nozzle " + fmt_len(p.nozzle) + ")";
      else if (shortest < p.nozzle)
        why = "a piece of its concave hinge would be " + fmt_len(shortest) + " mm long (< nozzle)";
      else if (convex < p.nozzle)
        why = "its convex hinge would be " + fmt_len(convex) + " mm long (< nozzle)";
    }
    trimmed_[s.module] = why.empty();
    (why.empty() ? prog_.stats.trimmed : prog_.stats.fallbacks)++;
    s.shape = why.empty() ? csg::PatchSolid::Shape::trimmed : csg::PatchSolid::Shape::fallback;
    s.why = why;
    if (why.empty()) s.hinge_concave = concave_len, s.hinge_convex = convex_len;
    if (!why.empty()) {
      note("component " + std::to_string(cg.id) + ", " + to_string(s.ref.kind) + " patch: keeps its rectangle: " + why);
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
  void merge_sweeps() {
    for (const auto& s : prog_.patches) {
      if (!trimmed_[s.module] || !sweep_.count(s.module)) continue;
      const std::string name = "trimmed_" + short_name(s.ref);
      auto it = std::find_if(prog_.modules.begin(), prog_.modules.end(),
                             [&](const csg::Module& m) { return m.name == name; });
      const Trim& t = trim_.at(s.module);
      csg::Module m = *it;
      m.doc = "Outline trimming of " + patch_name(s.ref) +
              " with its relief: its slab and sweep region at 90° intersected with the target; hinge webs kept whole.";
      m.body = csg::unite({csg::intersect({csg::unite({t.slab90, sweep_.at(s.module)}), csg::target_node()}), t.webs});
      prog_.modules.erase(it);
      prog_.modules.push_back(std::move(m));  // after the sweep module it calls
    }
  }

  // Spatial segmentation (paper Eq. 3–4, prototype order and blocks), in the 90° frame.
  void segment() {
    const double H = d_.base.height, D = d_.base.depth;
    std::vector<const ComponentGeometry*> cs;
    for (const auto& c : k_.components())
      if (c.id != 0) cs.push_back(&c);
    // V pass: vertical planes front to back (most negative y first); H pass: top to bottom.
    auto vorder = cs, horder = cs;
    std::stable_sort(vorder.begin(), vorder.end(),
                     [](auto a, auto b) { return a->vfold.origin.y < b->vfold.origin.y; });
    std::stable_sort(horder.begin(), horder.end(),
                     [](auto a, auto b) { return a->hfold.origin.z > b->hfold.origin.z; });
    std::vector<NodeP> blocks;
    for (const ComponentGeometry* c : vorder) {
      const double zv = c->vfold.origin.z, zc = c->hfold.origin.z, yv = c->vfold.origin.y;
      const csg::Box region{c->x0, c->x1, -D - 1, yv + kEps, Expr(zv) + g_f, Expr(zc) - g_f * 0.5};
      add_relief({c->id, PatchKind::vertical}, region, blocks, "sweep of the vertical patch toward the front");
      blocks.push_back(
          csg::box_node({Expr(c->x0 - kBlock) - g, Expr(c->x1 + kBlock) + g, -D - 1, kEps, -kEps, zc + kBlock},
                        "block of component " + std::to_string(c->id) + ": under its convex fold"));
    }
    blocks.clear();
    for (const ComponentGeometry* c : horder) {
      const double zh = c->hfold.origin.z, yh = c->hfold.origin.y, zv = c->vfold.origin.z, yv = c->vfold.origin.y;
      const csg::Box region{c->x0, c->x1, Expr(yh - c->b) + g_f * 0.5, Expr(yh) - g_f, zh - kEps, H + 1};
      add_relief({c->id, PatchKind::horizontal}, region, blocks, "sweep of the horizontal patch upward");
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

  void add_relief(PatchRef r, const csg::Box& region, const std::vector<NodeP>& blocks, const std::string& what) {
    const PrintParams& p = d_.print;
    if (region.z1.eval(p) <= region.z0.eval(p) || region.y1.eval(p) <= region.y0.eval(p)) return;
    std::vector<NodeP> parts{csg::box_node(region, what)};
    parts.insert(parts.end(), blocks.begin(), blocks.end());
    const std::string name = "relief_" + short_name(r), sweep = "sweep_" + short_name(r);
    prog_.modules.push_back({sweep,
                             "Sweep region of " + patch_name(r) + " minus the blocks of the components before it.",
                             parts.size() == 1 ? parts[0] : csg::subtract(parts)});
    prog_.modules.push_back({name, "Relief of " + patch_name(r) + ": its sweep region within the target.",
                             csg::intersect({csg::call(sweep), csg::target_node()})});
    const NodeP relief = csg::call(name);
    if (geo_->pieces(prog_, relief).empty()) {
      prog_.modules.resize(prog_.modules.size() - 2);
      return;
    }
    const double volume = geo_->volume(prog_, relief);
    prog_.stats.relief_volume += volume;
    for (auto& s : prog_.patches)
      if (s.ref == r) s.relief_volume = volume;
    relief_["patch_" + short_name(r)] = csg::call(name);
    sweep_["patch_" + short_name(r)] = csg::call(sweep);
  }

  // Flat solids whose outline component `id` cuts out of its ancestors (empty: both patches
  // are rectangles, so the footprint is cut).
  const std::vector<NodeP>& outline_of(int id) {
    if (auto it = outline_.find(id); it != outline_.end()) return it->second;
    std::vector<NodeP> parts;
    bool any_trim = false;
    for (const auto& s : prog_.patches) {
      if (s.ref.component != id) continue;
      const bool t = trimmed_.count(s.module) && trimmed_.at(s.module);
      any_trim |= t;
      parts.push_back(t ? csg::to_flat(s.ref.kind, s.pivot, csg::call("trimmed_" + short_name(s.ref)))
                        : csg::slab_node(s.slab));
    }
    if (!any_trim) parts.clear();
    return outline_[id] = parts;
  }

  // "": the patch body is one piece, or only loose islands; else why it is split.
  std::string split_reason(const csg::PatchSolid& s) {
    const auto pieces = geo_->pieces(prog_, s.body);
    if (pieces.size() <= 1) return "";
    for (const Box3& b : pieces) {
      if (reaches(s.ref, b, false) && !reaches(s.ref, b, true))
        return "the cut-outs of its children split it: a piece hangs on its convex fold only";
    }
    return "";
  }

  // Whether a piece (flat bounding box) of patch r reaches its concave end, or its convex end.
  bool reaches(PatchRef r, const Box3& b, bool concave_end) const {
    const ComponentGeometry& cg = k_.component(r.component);
    const bool vert = r.kind == PatchKind::vertical;
    const double y = concave_end ? (r.component == 0 ? 0.0 : vert ? cg.Y_V : cg.Y_H) : cg.Y_C;
    // Vertical patches (and the wall) run toward +y from their concave end.
    return vert == concave_end ? b.min.y <= y + 1e-3 : b.max.y >= y - 1e-3;
  }

  // Where the patch a concave fold is hinged to is trimmed away along the fold, the patch's end
  // would meet whatever lies beyond (an ancestor's material): cut a full-thickness strip g long
  // there, as for an overhang past the support's rectangle.
  std::vector<csg::Cut> unsupported_cuts(PatchRef r) {
    std::vector<csg::Cut> out;
    if (!target_ || r.component == 0) return out;
    const ComponentGeometry& cg = k_.component(r.component);
    const bool vert = r.kind == PatchKind::vertical;
    const PatchRef sup = vert ? cg.floor_support : cg.wall_support;
    if (sup.component == 0) return out;
    const csg::PatchSolid* sp = nullptr;
    for (const auto& p : prog_.patches)
      if (p.ref == sup) sp = &p;
    if (!sp || !trimmed_[sp->module]) return out;
    const ComponentGeometry& sg = k_.component(sup.component);
    const double yc = vert ? cg.Y_V : cg.Y_H, lo = std::max(cg.x0, sg.x0), hi = std::min(cg.x1, sg.x1);
    if (hi <= lo) return out;
    // The support's trimmed slab along the fold, on its side (vertical patches run toward +y).
    const double ya = vert ? yc - 4 * kEps : yc + kEps, yb = vert ? yc - kEps : yc + 4 * kEps;
    // In 2D, from the support's shadow (computed once per support): a corefinement per child was
    // a good part of bunny00's build.
    auto& shadow = shadow_[sp->module];
    if (shadow.empty())
      shadow = geo_->shadow(prog_, csg::to_flat(sup.kind, sp->pivot, csg::call("trimmed_" + short_name(sup))));
    const auto cover = x_cover_in_strip(shadow, lo - 1, hi + 1, ya, yb);
    double x = lo;
    auto gap = [&](double a, double b) {
      if (b - a <= kOverhangTol) return;
      // Past the web's lip too: with the slab trimmed away there, a lip left over would be a flap.
      const Expr y0 = vert ? Expr(yc - 1.0) : Expr(yc - kBlock) - g, y1 = vert ? Expr(yc + kBlock) + g : Expr(yc + 1.0);
      out.push_back({a, b, y0, y1,
                     "no support under the concave fold (" + patch_name(sup) + " is trimmed away at x [" + fmt_len(a) +
                         ", " + fmt_len(b) + "]): no hinge, gap g"});
    };
    for (const auto& [a, b] : cover) {
      gap(x, std::min(a, hi));
      x = std::max(x, b);
    }
    gap(x, hi);
    return out;
  }

  void assemble(csg::PatchSolid& s, bool final) {
    const Rect fr = k_.flat_rect(s.ref);
    const double margin = d_.print.g + 1.0;
    std::vector<NodeP> parts;
    const bool trimmed = trimmed_.count(s.module) && trimmed_.at(s.module);
    const auto rel = relief_.find(s.module);
    // Trimmed slab and relief are made at 90° and laid flat together; a rectangle slab is flat already.
    // The trimming of a patch with relief includes its sweep (see merge_sweeps).
    NodeP at90;
    if (trimmed)
      at90 = csg::call("trimmed_" + short_name(s.ref));
    else if (rel != relief_.end())
      at90 = rel->second;
    if (!at90) {
      parts.push_back(csg::slab_node(s.slab));
    } else {
      const NodeP laid = csg::to_flat(s.ref.kind, s.pivot, at90);
      parts.push_back(trimmed ? laid : csg::unite({csg::slab_node(s.slab), laid}));
      s.planar = false;
    }
    for (const auto& c : s.cuts) parts.push_back(csg::cut_node(c, target_ ? top_ : 1.0));
    for (const auto& c : unsupported_cuts(s.ref)) parts.push_back(csg::cut_node(c, top_));
    // Cut-outs of descendants overlapping this patch in the flat state.
    std::vector<Rect> made;
    for (const auto& dg : k_.components()) {
      if (dg.id == 0 || !k_.is_ancestor(s.ref.component, dg.id)) continue;
      const Rect f = k_.footprint(dg.id);
      const double ylo = std::max(f.y0, fr.y0), yhi = std::min(f.y1, fr.y1);
      if (yhi - ylo <= 1e-9 || f.x1 + margin <= fr.x0 || f.x0 - margin >= fr.x1) continue;
      const csg::Cut band{Expr(f.x0) - g, Expr(f.x1) + g, f.y0, f.y1, ""};
      const auto& outline = target_ ? outline_of(dg.id) : std::vector<NodeP>{};
      if (!outline.empty()) {
        // Holes of the grown outline are filled: ancestor material inside a ring would float.
        // One node per component, shared by all its ancestors: the engine evaluates it once.
        NodeP& cut = outline_cut_[dg.id];
        if (!cut) {
          const auto fill = geo_->outline_holes(prog_, csg::outline_cut(band, outline, top_, ""));
          cut =
              csg::outline_cut(band, outline, top_,
                               "cut-out of component " + std::to_string(dg.id) + ": its outline offset by g" +
                                   (fill.empty() ? "" : ", holes filled (decided at g = " + fmt_len(d_.print.g) + ")"),
                               fill);
        }
        parts.push_back(cut);
        s.planar = false;
        continue;
      }
      if (std::any_of(made.begin(), made.end(), [&](const Rect& m) { return contains(m, f); })) continue;
      made.push_back(f);
      csg::Cut c = band;
      c.why = "cut-out of component " + std::to_string(dg.id) + " (footprint widened by g in x)";
      if (s.planar) s.cuts.push_back(c);
      parts.push_back(csg::cut_node(c, target_ ? top_ : 1.0));
    }
    s.body = parts.size() == 1 ? parts[0] : csg::subtract(parts);
    if (target_ && final) remove_islands(s);
  }

  // Pieces that do not reach the patch's concave end are removed (SPEC §4.6).
  void remove_islands(csg::PatchSolid& s) {
    const auto pieces = geo_->pieces(prog_, s.body);
    if (pieces.size() <= 1) return;
    std::vector<NodeP> parts{s.body};
    std::vector<size_t> kept;
    std::vector<Box3> islands;
    for (size_t i = 0; i < pieces.size(); ++i) {
      if (reaches(s.ref, pieces[i], true))
        kept.push_back(i);
      else
        islands.push_back(pieces[i]);
    }
    // Boxes on a 1e-6 mm grid, in order of place: a piece's box comes from interval bounds of exact
    // points, which differ in the last bits with what was computed before (and with the compiler's
    // optimisation); the file must not.
    const auto snap = [](const Vec3& v) {
      return Vec3(std::round(v.x * 1e6) / 1e6, std::round(v.y * 1e6) / 1e6, std::round(v.z * 1e6) / 1e6);
    };
    for (Box3& b : islands) b = {snap(b.min), snap(b.max)};
    std::sort(islands.begin(), islands.end(), [](const Box3& a, const Box3& b) {
      return std::tie(a.min.x, a.min.y, a.min.z, a.max.x, a.max.y, a.max.z) <
             std::tie(b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z);
    });
    for (const Box3& b : islands) {
      const Box3 grown{snap(b.min - Vec3(kEps)), snap(b.max + Vec3(kEps))};
      if (geo_->pieces_meet(prog_, s.body, kept, grown)) {
        note(patch_name(s.ref) + ": an island at x [" + fmt_len(b.min.x) + ", " + fmt_len(b.max.x) +
             "] is kept: its box overlaps the hinged part");
        continue;
      }
      parts.push_back(csg::box_node({grown.min.x, grown.max.x, grown.min.y, grown.max.y, grown.min.z, grown.max.z},
                                    "island: not connected to the concave hinge, removed"));
      prog_.stats.islands++;
      note(patch_name(s.ref) + ": removed an island at x [" + fmt_len(b.min.x) + ", " + fmt_len(b.max.x) + "], y [" +
           fmt_len(b.min.y) + ", " + fmt_len(b.max.y) + "]");
    }
    if (parts.size() > 1) s.body = csg::subtract(parts);
  }
};

}  // namespace

csg::Program build_program(const Design& d, const Kinematics& k, const Mesh* target, csg::Geometry* geometry,
                           const std::function<void(const std::string&)>& progress) {
  if (target && !geometry) throw Error("internal: a pop-up with a target is built with a geometry oracle");
  Builder b(d, k, target, geometry);
  b.progress = progress;
  return b.run();
}

}  // namespace popup90
