// Step 4 and the end of step 5: connectivity. A trimmed patch that its children's cut-outs split
// so that a piece hangs on its convex fold only keeps its rectangle (the prototype's second
// pass); pieces of a body not connected to its concave hinge (islands) are removed (SPEC §4.6).
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <tuple>

#include "build_state.hpp"
#include "popup90/base/error.hpp"

namespace popup90::build {

namespace {

// "": the patch body is one piece, or only loose islands; else why it is split.
std::string split_reason(Build& b, const csg::PatchSolid& s) {
  const auto pieces = b.geo->pieces(b.prog, s.body);
  if (pieces.size() <= 1) return "";
  for (const Box3& box : pieces)
    if (reaches(b.k, s.ref, box, false) && !reaches(b.k, s.ref, box, true))
      return "the cut-outs of its children split it: a piece hangs on its convex fold only";
  return "";
}

// Boxes on a 1e-6 mm grid: a piece's box comes from interval bounds of exact points, which differ
// in the last bits with what was computed before (and with the compiler's optimisation); the file
// must not.
Vec3 snap(const Vec3& v) {
  return Vec3(std::round(v.x * 1e6) / 1e6, std::round(v.y * 1e6) / 1e6, std::round(v.z * 1e6) / 1e6);
}

// When the hinged part (`kept`) reaches into the box of piece `island` of s's body (a lobe of the
// target beside the part that goes on, touching it at an edge or a point: no print holds it): the
// octants of the box that hold some of the island and none of the hinged part, down to 1/64 of
// its size, and there the octants that hold both (a notch of at most that size in the hinged
// part, where the two touch). Empty unless cutting them removes the island and splits nothing else
// (`pieces`: how many the body has).
constexpr const char* kBesideWhy = "island beside the hinged part: the part of its box clear of it, removed";

std::vector<Box3> octants_clear(Build& b, const csg::PatchSolid& s, size_t pieces, size_t island,
                                const std::vector<size_t>& kept, const Box3& box, double drift) {
  const std::vector<size_t> self{island};
  std::vector<Box3> cells;
  // An island that touches the hinged part along a face, not at an edge or a point, would take
  // up to 8^6 cells: past a budget it is left (and said), as when no cell is clear.
  constexpr int kBudget = 1500;
  int asked = 0;
  std::function<void(const Box3&, int)> clear = [&](const Box3& c, int depth) {
    if (++asked > kBudget || !b.geo->pieces_meet(b.prog, s.body, self, c)) return;
    if (depth == 0 || !b.geo->pieces_meet(b.prog, s.body, kept, c)) return cells.push_back(c);
    const Vec3 mid = snap(0.5 * (c.min + c.max));
    for (int o = 0; o < 8; ++o)
      clear({{o & 1 ? mid.x : c.min.x, o & 2 ? mid.y : c.min.y, o & 4 ? mid.z : c.min.z},
             {o & 1 ? c.max.x : mid.x, o & 2 ? c.max.y : mid.y, o & 4 ? c.max.z : mid.z}},
            depth - 1);
  };
  // Searched in the box grown by the drift (below any slab where the island is slab), so the
  // cells at its edges reach as far as the island may grow at other values (a smaller g_f
  // lengthens a patch's body at its far end: the held-out elephant at g_f 0.4 kept a 0.04 mm
  // slice of its island there).
  const double z0 = box.min.z <= -b.d.print.T + 1e-3 ? -b.top : box.min.z - drift;
  clear({snap({box.min.x - drift, box.min.y - drift, z0}), snap(box.max + Vec3(drift))}, 6);
  std::vector<NodeP> trial{s.body};
  for (const Box3& c : cells)
    trial.push_back(csg::box_node({c.min.x, c.max.x, c.min.y, c.max.y, c.min.z, c.max.z}, kBesideWhy));
  if (asked > kBudget || cells.empty() || b.geo->pieces(b.prog, csg::subtract(trial)).size() != pieces - 1) return {};
  return cells;
}

}  // namespace

// A fallback changes outlines (its ancestors' cut-outs), so repeat until nothing changes.
void fall_back_split(Build& b) {
  for (bool changed = true; changed;) {
    changed = false;
    for (auto& s : b.prog.patches) {
      if (s.ref.component == 0 || !b.trimmed(s.ref)) continue;
      csg::PatchSolid trial = s;
      assemble(b, trial, false);
      const std::string why = split_reason(b, trial);
      if (why.empty()) {
        s.body = trial.body;  // final unless a later fallback changes an outline
        continue;
      }
      b.patch[s.ref].trimmed = false;
      b.notes.stats.trimmed--, b.notes.stats.fallbacks++;
      PatchNotes& pn = b.notes.patches[s.ref];
      pn.shape = PatchNotes::Shape::fallback;
      pn.why = why;
      pn.hinge_concave = pn.hinge_convex = 0;
      b.note("component " + std::to_string(s.ref.component) + ", " + to_string(s.ref.kind) +
             " patch: keeps its rectangle: " + why);
      s.doc += " Not trimmed after all (fallback to the rectangle): " + why + ".";
      b.outline.clear();
      b.outline_cut.clear();
      changed = true;
    }
  }
}

void remove_islands(Build& b, csg::PatchSolid& s) {
  const auto pieces = b.geo->pieces(b.prog, s.body);
  if (pieces.size() <= 1) return;
  std::vector<NodeP> parts{s.body};
  std::vector<size_t> kept;
  std::vector<std::pair<Box3, size_t>> islands;  // box, index into pieces
  for (size_t i = 0; i < pieces.size(); ++i) {
    if (reaches(b.k, s.ref, pieces[i], true))
      kept.push_back(i);
    else
      islands.emplace_back(pieces[i], i);
  }
  // A thin island's box holds it at the corners of the ranges too: a piece under 1 mm across is
  // a wedge whose tip slides far as the parameters move its faces (the held-out mushroom's, 0.2 mm
  // of relief beside a child's cut-out: 0.55 mm at both ends for g_f 0.5 -> 0.4, where `drift`
  // below allows 0.2, and four crumbs were left). A thicker one is bounded by cut-outs and
  // trimmed edges, which move by about g's range (`drift`); measuring every island so would
  // evaluate its whole patch four times more (the shipped bunny's base wall: 3.4 s).
  auto thin = [](const Box3& c) { return glm::any(glm::lessThan(c.max - c.min, Vec3(1.0))); };
  if (std::any_of(islands.begin(), islands.end(), [&](const auto& i) { return thin(i.first); })) {
    const std::vector<std::pair<Box3, size_t>> here = islands;
    for (const PrintParams& q : range_corners(b.d.print, b.prog.ranges))
      for (const Box3& piece : b.geo->at(q).pieces(b.prog, s.body)) {
        if (reaches(b.k, s.ref, piece, true)) continue;
        for (size_t j = 0; j < islands.size(); ++j) {
          const Box3& near = here[j].first;  // a thin island at this file's values, 1 mm around
          if (!thin(near) || glm::any(glm::greaterThan(piece.min, near.max + Vec3(1))) ||
              glm::any(glm::lessThan(piece.max, near.min - Vec3(1))))
            continue;
          Box3& box = islands[j].first;
          box = {glm::min(box.min, piece.min), glm::max(box.max, piece.max)};
        }
      }
  }
  // In order of place (snap: on the 1e-6 mm grid).
  for (auto& [box, i] : islands) box = {snap(box.min), snap(box.max)};
  std::sort(islands.begin(), islands.end(), [](const auto& a, const auto& c) {
    const Box3 &p = a.first, &q = c.first;
    return std::tie(p.min.x, p.min.y, p.min.z, p.max.x, p.max.y, p.max.z) <
           std::tie(q.min.x, q.min.y, q.min.z, q.max.x, q.max.y, q.max.z);
  });
  // An island's box must still hold it at every value the ranges offer: as g shrinks, the cut-outs
  // around it narrow and it grows as much; T and g_f move its edges a little too. So its box
  // reaches below any slab (where the island is slab) and as far past it as the hinged part leaves
  // room for, with as much again to spare for the hinged part moving toward it.
  const double drift = b.d.print.g - b.prog.ranges.g.lo + 0.1;  // how far its edges may move (mm)
  for (const auto& [box, island] : islands) {
    std::optional<Box3> cut;
    for (const double m : {2 * drift, drift, 0.0}) {
      const double grow = m > 0 ? m : kEps, spare = m > 0 ? drift : 0.0;
      const double z0 = m > 0 && box.min.z <= -b.d.print.T + 1e-3 ? -b.top : box.min.z - grow;
      const Box3 c{snap({box.min.x - grow, box.min.y - grow, z0}), snap(box.max + Vec3(grow))};
      const Box3 room{snap(c.min - Vec3(spare, spare, 0)), snap(c.max + Vec3(spare))};
      if (!b.geo->pieces_meet(b.prog, s.body, kept, room)) {
        cut = c;
        break;
      }
    }
    std::vector<Box3> cuts;
    if (cut)
      cuts = {*cut};
    else
      cuts = octants_clear(b, s, pieces.size(), island, kept, box, drift);
    if (cuts.empty()) {
      b.note(patch_name(s.ref) + ": an island at x [" + fmt_len(box.min.x) + ", " + fmt_len(box.max.x) +
             "] is kept: its box overlaps the hinged part");
      continue;
    }
    for (const Box3& c : cuts)
      parts.push_back(csg::box_node({c.min.x, c.max.x, c.min.y, c.max.y, c.min.z, c.max.z},
                                    cut ? "island: not connected to the concave hinge, removed" : kBesideWhy));
    b.notes.stats.islands++;
    b.note(patch_name(s.ref) + ": removed an island" + (cut ? "" : " beside the hinged part") + " at x [" +
           fmt_len(box.min.x) + ", " + fmt_len(box.max.x) + "], y [" + fmt_len(box.min.y) + ", " + fmt_len(box.max.y) +
           "]" + (cut ? "" : " (" + std::to_string(cuts.size()) + " boxes)"));
  }
  if (parts.size() > 1) s.body = csg::subtract(parts);
}

}  // namespace popup90::build
