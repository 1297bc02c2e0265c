#include "popup90/geom/projection.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <unordered_map>

#include "popup90/geom/clipper_rings.hpp"

namespace popup90 {

namespace {
uint64_t key(uint32_t a, uint32_t b) { return (uint64_t(a) << 32) | b; }

using clip::to_path;
using clip::to_ring;
}  // namespace

namespace clip {
ClipperLib::Path to_path(const Ring& r) {
  ClipperLib::Path p;
  for (const auto& q : r)
    p.emplace_back(std::llround(q[0] * kClipperUnitsPerMm), std::llround(q[1] * kClipperUnitsPerMm));
  return p;
}

Ring to_ring(const ClipperLib::Path& p) {
  Ring r;
  for (const auto& q : p) r.push_back({q.X / kClipperUnitsPerMm, q.Y / kClipperUnitsPerMm});
  return r;
}

ClipperLib::Paths offset(const ClipperLib::Paths& in, double mm, ClipperLib::JoinType join, double limit, double arc) {
  ClipperLib::ClipperOffset off(limit, arc * kClipperUnitsPerMm);
  off.AddPaths(in, join, ClipperLib::etClosedPolygon);
  ClipperLib::Paths out;
  off.Execute(out, mm * kClipperUnitsPerMm);
  return out;
}
}  // namespace clip

std::vector<Ring> project_up(const Mesh& m, double clean) {
  // The upward-facing triangles form surface patches; the winding number of a patch's projected
  // boundary at a point counts the sheets above it (all positive), so the non-zero union of the
  // boundary loops is the shadow. Far fewer edges for Clipper than one path per triangle.
  std::unordered_map<uint64_t, int> edges;  // directed boundary edges, multiplicity
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &d = m.vertices[t[2]];
    if ((b.x - a.x) * (d.y - a.y) - (d.x - a.x) * (b.y - a.y) <= 0) continue;  // faces down or sideways
    for (int i = 0; i < 3; ++i) {
      const uint32_t u = t[i], v = t[(i + 1) % 3];
      if (u == v) continue;
      auto rev = edges.find(key(v, u));
      if (rev != edges.end() && rev->second > 0) {
        if (--rev->second == 0) edges.erase(rev);  // shared by two up-facing triangles: inside
      } else {
        ++edges[key(u, v)];
      }
    }
  }
  std::unordered_multimap<uint32_t, uint32_t> out_of;  // vertex -> end of a boundary edge from it
  for (const auto& [k, n] : edges)
    for (int i = 0; i < n; ++i) out_of.emplace(uint32_t(k >> 32), uint32_t(k & 0xffffffffu));
  ClipperLib::Clipper c;
  auto grid = [&](uint32_t v) {
    return ClipperLib::IntPoint(std::llround(m.vertices[v].x * kClipperUnitsPerMm),
                                std::llround(m.vertices[v].y * kClipperUnitsPerMm));
  };
  // Every vertex has as many boundary edges in as out: walking from any edge returns to its start.
  while (!out_of.empty()) {
    auto it = out_of.begin();
    const uint32_t start = it->first;
    ClipperLib::Path loop{grid(start)};
    uint32_t at = it->second;
    out_of.erase(it);
    while (at != start) {
      loop.push_back(grid(at));
      auto nx = out_of.find(at);
      if (nx == out_of.end()) break;  // not closed (an open mesh): keep what was walked
      at = nx->second;
      out_of.erase(nx);
    }
    if (loop.size() >= 3) c.AddPath(loop, ClipperLib::ptSubject, true);
  }
  ClipperLib::Paths out;
  c.Execute(ClipperLib::ctUnion, out, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  if (clean > 0) ClipperLib::CleanPolygons(out, clean * kClipperUnitsPerMm);
  std::vector<Ring> rings;
  for (const auto& p : out) rings.push_back(to_ring(p));
  return rings;
}

std::vector<Ring> filled_union(const std::vector<Ring>& rings) {
  ClipperLib::Clipper c;
  for (const Ring& r : rings) c.AddPath(to_path(r), ClipperLib::ptSubject, true);
  ClipperLib::Paths all;
  c.Execute(ClipperLib::ctUnion, all, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  std::vector<Ring> out;
  for (const auto& p : all)
    if (ClipperLib::Orientation(p)) out.push_back(to_ring(p));
  return out;
}

namespace {
// The x extents of the outer rings of `paths`, merged. A connected region's projection on x is
// an interval, and the outer ring spans it (holes lie inside).
std::vector<std::pair<double, double>> x_extents(const ClipperLib::Paths& paths) {
  std::vector<std::pair<double, double>> iv;
  for (const auto& p : paths) {
    if (p.empty() || !ClipperLib::Orientation(p)) continue;
    ClipperLib::cInt lo = p[0].X, hi = p[0].X;
    for (const auto& q : p) lo = std::min(lo, q.X), hi = std::max(hi, q.X);
    iv.emplace_back(lo / kClipperUnitsPerMm, hi / kClipperUnitsPerMm);
  }
  std::sort(iv.begin(), iv.end());
  std::vector<std::pair<double, double>> out;
  for (const auto& i : iv) {
    if (!out.empty() && i.first <= out.back().second + 1e-9)
      out.back().second = std::max(out.back().second, i.second);
    else
      out.push_back(i);
  }
  return out;
}

// The strip x [x0, x1] × y [y0, y1] intersected with the shadow `rings`.
ClipperLib::Paths clip_strip(const std::vector<Ring>& rings, double x0, double x1, double y0, double y1) {
  ClipperLib::Clipper c;
  c.AddPath(to_path({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}), ClipperLib::ptSubject, true);
  for (const Ring& r : rings) c.AddPath(to_path(r), ClipperLib::ptClip, true);
  ClipperLib::Paths out;
  c.Execute(ClipperLib::ctIntersection, out, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  return out;
}
}  // namespace

std::vector<std::pair<double, double>> x_cover_in_strip(const std::vector<Ring>& rings, double x0, double x1, double y0,
                                                        double y1) {
  return x_extents(clip_strip(rings, x0, x1, y0, y1));
}

std::vector<std::pair<double, double>> x_clear_in_strip(const std::vector<Ring>& rings, double x0, double x1, double y0,
                                                        double y1) {
  std::vector<std::pair<double, double>> out;
  double x = x0;
  for (const auto& [a, b] : x_cover_in_strip(rings, x0, x1, y0, y1)) {
    if (a > x) out.emplace_back(x, a);
    x = std::max(x, b);
  }
  if (x < x1) out.emplace_back(x, x1);
  return out;
}

NarrowParts narrow_parts(const std::vector<Ring>& top, double width) {
  using namespace ClipperLib;
  // United first: the rings may overlap (the shadows of several solids).
  Clipper all;
  for (const Ring& ring : top) all.AddPath(to_path(ring), ptSubject, true);
  Paths view;
  all.Execute(ctUnion, view, pftNonZero, pftNonZero);
  // Cleaned as a slicer cleans a slice: hairs thinner than 2 kSliceHair go (an opening) and cracks
  // narrower than 2 kSliceClosing close (a closing, as PrusaSlicer's slice_closing_radius does).
  // The STL's float rounding leaves both where it turns a sliver of an up-facing surface over: a
  // crack made the material on one side of it a 0.3 mm² "strip" of its own (bunny g_f 0.55), a
  // hair along a wedge's tip made the tip look 2.7 mm long (torus g_f 0.6).
  auto grow = [](const Paths& in, double d) { return clip::offset(in, d, jtMiter, 4.0); };
  view = grow(grow(view, -kSliceHair), kSliceHair);
  view = grow(grow(view, kSliceClosing), -kSliceClosing);
  // A strip exactly `width` wide is not narrower (the constraints' sliver rule allows it): the
  // opening is 1 µm narrower, or the shrinking would erase it.
  const double half = (width - 0.001) / 2;
  const Paths opened = grow(grow(view, -half), half);
  Clipper diff;
  diff.AddPaths(view, ptSubject, true);
  diff.AddPaths(opened, ptClip, true);
  Paths lost_paths;
  diff.Execute(ctDifference, lost_paths, pftNonZero, pftNonZero);
  // What it loses, without the skin of the outline's facets that no opening gives back exactly
  // (a tip's skin along a trimmed edge made the tip look 1.9 mm long: torus g 0.6).
  Clipper skinless;
  skinless.AddPaths(grow(grow(lost_paths, -kSliceHair), kSliceHair), ptSubject, true);
  PolyTree lost;
  skinless.Execute(ctUnion, lost, pftNonZero, pftNonZero);
  auto outers = [](const Paths& ps) {
    return std::count_if(ps.begin(), ps.end(), [](const Path& q) { return Orientation(q); });
  };
  NarrowParts r;
  r.bridges = outers(opened) > outers(view);
  for (const Path& q : opened) r.opened.push_back(to_ring(q));
  const double mm2 = kClipperUnitsPerMm * kClipperUnitsPerMm;
  // Outer rings are the tree's even-depth nodes; their children are holes.
  std::vector<const PolyNode*> todo(lost.Childs.begin(), lost.Childs.end());
  while (!todo.empty()) {
    const PolyNode* n = todo.back();
    todo.pop_back();
    NarrowPart part;
    part.has_holes = !n->Childs.empty();
    double a = Area(n->Contour);
    for (const PolyNode* h : n->Childs) {
      a += Area(h->Contour);  // negative
      todo.insert(todo.end(), h->Childs.begin(), h->Childs.end());
    }
    part.area = std::abs(a) / mm2;
    cInt x0 = n->Contour[0].X, x1 = x0, y0 = n->Contour[0].Y, y1 = y0;
    for (const auto& q : n->Contour) {
      x0 = std::min(x0, q.X), x1 = std::max(x1, q.X), y0 = std::min(y0, q.Y), y1 = std::max(y1, q.Y);
      part.ring.push_back({q.X / kClipperUnitsPerMm, q.Y / kClipperUnitsPerMm});
    }
    if (!Orientation(n->Contour)) std::reverse(part.ring.begin(), part.ring.end());
    part.x0 = x0 / kClipperUnitsPerMm, part.x1 = x1 / kClipperUnitsPerMm;
    part.y0 = y0 / kClipperUnitsPerMm, part.y1 = y1 / kClipperUnitsPerMm;
    part.length = std::max(part.x1 - part.x0, part.y1 - part.y0);
    r.parts.push_back(std::move(part));
  }
  // In order of place, whatever order Clipper's tree had.
  std::sort(r.parts.begin(), r.parts.end(), [](const NarrowPart& p, const NarrowPart& q) {
    return std::tie(p.x0, p.y0, p.x1, p.y1) < std::tie(q.x0, q.y0, q.x1, q.y1);
  });
  return r;
}

}  // namespace popup90
