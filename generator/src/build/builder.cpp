// The geometry of paper §5 (prototype analysis §3), as a CSG tree, built in steps (one file each
// in src/build/: slabs, trim, relief, cutouts, islands):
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
//  - pieces of a patch not connected to its concave hinge (islands) are removed;
//  - with a target, what of the print's top view is narrower than the nozzle is cut away.
#include "popup90/build/builder.hpp"

#include <algorithm>

#include "build_state.hpp"
#include "popup90/base/error.hpp"

namespace popup90 {

namespace build {

Build::Build(const Design& d, const Kinematics& k, bool has_target, csg::Geometry* geo)
    : d(d), k(k), has_target(has_target), geo(geo), top(std::max(d.base.height, d.base.depth) + 1.0) {
  prog.name = d.name;
  prog.defaults = d.print;
  prog.ranges = param_ranges(d, has_target);
  prog.card = k.card();
  if (has_target) prog.target_file = d.name + ".target.stl";
}

bool Build::trimmed(PatchRef r) const {
  const auto it = patch.find(r);
  return it != patch.end() && it->second.trimmed;
}

csg::PatchSolid* Build::solid(PatchRef r) {
  for (auto& s : prog.patches)
    if (s.ref == r) return &s;
  return nullptr;
}

std::string short_name(PatchRef r) {
  return r.component == 0 ? (r.kind == PatchKind::vertical ? "wall" : "floor")
                          : std::to_string(r.component) + "_" + to_string(r.kind);
}

bool reaches(const Kinematics& k, PatchRef r, const Box3& b, bool concave_end) {
  const ComponentGeometry& cg = k.component(r.component);
  const bool vert = r.kind == PatchKind::vertical;
  const double y = concave_end ? (r.component == 0 ? 0.0 : vert ? cg.Y_V : cg.Y_H) : cg.Y_C;
  // Vertical patches (and the wall) run toward +y from their concave end.
  return vert == concave_end ? b.min.y <= y + 1e-3 : b.max.y >= y - 1e-3;
}

}  // namespace build

Built build_program(const Design& d, const Kinematics& k, const Mesh* target, csg::Geometry* geometry,
                    const std::function<void(const std::string&)>& progress) {
  using namespace build;
  if (target && !geometry) throw Error("internal: a pop-up with a target is built with a geometry oracle");
  Build b(d, k, target != nullptr, geometry);
  b.progress = progress;
  std::vector<PatchRef> refs{{0, PatchKind::vertical}, {0, PatchKind::horizontal}};
  for (const auto& c : d.components)
    refs.push_back({c.id, PatchKind::vertical}), refs.push_back({c.id, PatchKind::horizontal});
  for (const PatchRef& r : refs) {
    b.prog.patches.push_back(slab_patch(b, r));
    b.notes.patches[r] = {};  // every patch has notes (a rectangle until a step says otherwise)
  }
  b.notes.stats.patches = static_cast<int>(refs.size()) - 2;
  if (target) {
    std::vector<csg::Interval> ranges;
    for (const auto& c : k.components())
      if (c.id != 0) ranges.emplace_back(c.x0, c.x1);
    geometry->plan_target(ranges);
    for (size_t i = 2; i + 1 < b.prog.patches.size(); i += 2) {
      b.tell("trimming component " + std::to_string(i / 2) + " of " + std::to_string(b.prog.patches.size() / 2 - 1));
      trim(b, b.prog.patches[i], b.prog.patches[i + 1]);
    }
    b.tell("segmenting the space");
    segment(b);
    merge_sweeps(b);
    fall_back_split(b);
  }
  for (size_t i = 0; i < b.prog.patches.size(); ++i) {
    b.tell("assembling patch " + std::to_string(i + 1) + " of " + std::to_string(b.prog.patches.size()));
    csg::PatchSolid& s = b.prog.patches[i];
    // Trimmed patches were assembled by fall_back_split (nothing changed since).
    if (s.ref.component != 0 && b.trimmed(s.ref) && s.body)
      remove_islands(b, s);
    else
      assemble(b, s, true);
  }
  if (target) {
    b.tell("removing strips narrower than the nozzle");
    remove_strips(b);
  }
  // Trimmings of patches that fell back are used by nothing, nor is the relief of a trimmed
  // patch (its trimming holds its sweep).
  std::vector<std::string> unused;
  for (const auto& s : b.prog.patches)
    unused.push_back(b.trimmed(s.ref) ? relief_module(s.ref) : trimming_module(s.ref));
  std::erase_if(b.prog.modules,
                [&](const csg::Module& m) { return std::find(unused.begin(), unused.end(), m.name) != unused.end(); });
  return {std::move(b.prog), std::move(b.notes)};
}

}  // namespace popup90
