// Step 6: no strip narrower than the nozzle (SPEC §4.6, issue 15): a strip of the print's top
// view that a nozzle cannot trace (its opening by the nozzle width loses it: slivers along
// trimmed edges and cut-outs, flaps) is cut out of the patches it belongs to, as the slicer
// would drop it anyway; pieces that come loose are islands and go too.
#include <algorithm>
#include <cmath>

#include "build_state.hpp"
#include "popup90/base/error.hpp"
#include "popup90/geom/clipper_rings.hpp"
#include "popup90/model/constraints.hpp"

namespace popup90::build {

namespace {

using clip::to_path;

// Whether the shadow `rings` and the polygon `ring` share area.
bool overlaps(const std::vector<Ring>& rings, const Ring& ring) {
  ClipperLib::Clipper c;
  for (const Ring& r : rings) c.AddPath(to_path(r), ClipperLib::ptSubject, true);
  c.AddPath(to_path(ring), ClipperLib::ptClip, true);
  ClipperLib::Paths both;
  c.Execute(ClipperLib::ctIntersection, both, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  double a = 0;
  for (const auto& p : both) a += std::abs(ClipperLib::Area(p));
  return a > 1e-4 * kClipperUnitsPerMm * kClipperUnitsPerMm;
}

ClipperLib::Paths offset(const ClipperLib::Paths& in, double d) {
  return clip::offset(in, d, ClipperLib::jtMiter, 4.0);
}

// The cut that removes strip `n` at every parameter value the ranges offer, as polygons without
// holes (empty: none found). A strip moves with the parameters (where the target meets a patch at
// a shallow angle, T moves a trimmed edge far; a wedge's tip slides along it), and a cut that
// missed the moved strip's end would leave a loose crumb. So the cut reaches `reach` mm around the
// strip through empty space and the strip's own kind, but stops `bite` mm inside the material the
// nozzle can trace (`opened`), which it never crosses.
std::vector<Ring> strip_cut(const NarrowPart& n, const ClipperLib::Paths& opened, double reach, double bite) {
  const ClipperLib::Paths strip{to_path(n.ring)};
  ClipperLib::Clipper c;
  c.AddPaths(offset(strip, reach), ClipperLib::ptSubject, true);
  c.AddPaths(offset(opened, -bite), ClipperLib::ptClip, true);
  ClipperLib::PolyTree tree;
  c.Execute(ClipperLib::ctDifference, tree, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  std::vector<Ring> out;
  for (const ClipperLib::PolyNode* part : tree.Childs) {
    // Only the pieces that hold the strip; a piece around kept material is no polygon to cut.
    ClipperLib::Clipper meet;
    meet.AddPath(part->Contour, ClipperLib::ptSubject, true);
    meet.AddPaths(strip, ClipperLib::ptClip, true);
    ClipperLib::Paths both;
    meet.Execute(ClipperLib::ctIntersection, both, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    if (both.empty()) continue;
    if (!part->Childs.empty()) return {};
    ClipperLib::Path q = part->Contour;
    ClipperLib::CleanPolygon(q, 10);
    if (q.size() < 3) continue;
    if (!ClipperLib::Orientation(q)) ClipperLib::ReversePath(q);
    out.push_back(clip::to_ring(q));
  }
  return out;
}

// Whether narrow part `n` touches two or more separate pieces of the traced material `opened`.
bool bridges(const NarrowPart& n, const ClipperLib::Paths& opened) {
  const ClipperLib::Paths near = offset({to_path(n.ring)}, 0.002);
  int touched = 0;
  for (const ClipperLib::Path& piece : opened) {
    if (!ClipperLib::Orientation(piece)) continue;  // a hole of a piece, not a piece
    ClipperLib::Clipper c;
    c.AddPaths(near, ClipperLib::ptSubject, true);
    c.AddPath(piece, ClipperLib::ptClip, true);
    ClipperLib::Paths both;
    c.Execute(ClipperLib::ctIntersection, both, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    if (!both.empty() && ++touched == 2) return true;
  }
  return false;
}

// Thin rectangles along every hinge gap's centre line where it is a hinge (what the printability
// check samples): a narrow part across one may be a hinge piece a nozzle long, never cut.
std::vector<Ring> hinge_lines(const Build& b) {
  std::vector<Ring> out;
  for (const HingeGap& g : hinge_gaps(b.k, b.d.print))
    for (const HingePiece& h : g.pieces)
      out.push_back({{h.x0, g.y - 0.01}, {h.x1, g.y - 0.01}, {h.x1, g.y + 0.01}, {h.x0, g.y + 0.01}});
  return out;
}

}  // namespace

void remove_strips(Build& b) {
  const double nozzle = b.d.print.nozzle;
  std::vector<std::vector<Ring>> shadows;
  std::vector<Ring> top;
  for (const auto& s : b.prog.patches) {
    shadows.push_back(b.geo->shadow(b.prog, s.body));
    top.insert(top.end(), shadows.back().begin(), shadows.back().end());
  }
  const NarrowParts narrow = narrow_parts(top, nozzle);
  ClipperLib::Paths opened;
  for (const Ring& r : narrow.opened) opened.push_back(to_path(r));
  const std::vector<Ring> hinges = hinge_lines(b);
  std::vector<std::vector<Ring>> cuts(b.prog.patches.size());
  for (const NarrowPart& n : narrow.parts) {
    // Below 0.01 mm² a slicer prints nothing of it and the printability check ignores it, but
    // one of half that may grow past 0.01 at other parameter values; a part around kept
    // material is no polygon to cut; a hinge is the fold check's to judge.
    // Any bridge between two pieces of what a nozzle traces goes, however small: the slicer
    // would print the pieces apart (held-out cow: a 0.6 mm² corner of a patch on a hair-thin neck).
    if ((n.area < 0.005 && !bridges(n, opened)) || n.has_holes || overlaps(hinges, n.ring)) continue;
    // 3 mm: a wedge's tip slides along it as far as that across the ranges (1–2 mm left crumbs
    // on the grid test's designs). 1 µm into traced material, no more: where that is just a
    // nozzle wide, a deeper bite would leave a new strip. Where that reach would ring a small
    // piece of traced material (no polygon without holes then), it reaches less far.
    std::vector<Ring> cut;
    for (const double reach : {3.0, 1.0, 0.3})
      if (!(cut = strip_cut(n, opened, reach, 0.001)).empty()) break;
    if (cut.empty()) continue;
    for (size_t i = 0; i < b.prog.patches.size(); ++i)
      if (overlaps(shadows[i], n.ring)) cuts[i].insert(cuts[i].end(), cut.begin(), cut.end());
    b.notes.stats.strips++;
    b.note("removed a strip narrower than the nozzle (" + fmt_len(n.area) + " mm², " + fmt_len(n.length) +
           " mm long) at x [" + fmt_len(n.x0) + ", " + fmt_len(n.x1) + "], y [" + fmt_len(n.y0) + ", " + fmt_len(n.y1) +
           "]");
  }
  for (size_t i = 0; i < b.prog.patches.size(); ++i) {
    if (cuts[i].empty()) continue;
    csg::PatchSolid& s = b.prog.patches[i];
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Ring& r : cuts[i])
      for (const auto& q : r)
        x0 = std::min(x0, q[0]), x1 = std::max(x1, q[0]), y0 = std::min(y0, q[1]), y1 = std::max(y1, q[1]);
    const csg::Cut band{x0 - 1, x1 + 1, y0 - 1, y1 + 1, ""};
    s.body = csg::subtract(
        {s.body,
         csg::outline_cut(band, {}, b.top, "strips narrower than the nozzle (decided at the design's values), removed",
                          cuts[i])});
    remove_islands(b, s);
  }
}

}  // namespace popup90::build
