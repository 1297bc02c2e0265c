#include "popup90/projection.hpp"

#include <cmath>

#include <polyclipping/clipper.hpp>

namespace popup90 {

std::vector<Ring> project_up(const Mesh& m, double clean) {
  ClipperLib::Clipper c;
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &d = m.vertices[t[2]];
    if ((b.x - a.x) * (d.y - a.y) - (d.x - a.x) * (b.y - a.y) <= 0) continue;  // faces down or sideways
    ClipperLib::Path tri;
    for (const Vec3* v : {&a, &b, &d})
      tri.emplace_back(std::llround(v->x * kClipperUnitsPerMm), std::llround(v->y * kClipperUnitsPerMm));
    c.AddPath(tri, ClipperLib::ptSubject, true);
  }
  ClipperLib::Paths out;
  c.Execute(ClipperLib::ctUnion, out, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  if (clean > 0) ClipperLib::CleanPolygons(out, clean * kClipperUnitsPerMm);
  std::vector<Ring> rings;
  for (const auto& p : out) {
    Ring r;
    for (const auto& q : p) r.push_back({q.X / kClipperUnitsPerMm, q.Y / kClipperUnitsPerMm});
    rings.push_back(std::move(r));
  }
  return rings;
}

}  // namespace popup90
