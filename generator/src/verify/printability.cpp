#include "popup90/verify/printability.hpp"

#include <algorithm>
#include <cmath>

#include "popup90/base/error.hpp"
#include "popup90/geom/projection.hpp"
#include "popup90/model/constraints.hpp"

namespace popup90 {

Printability check_printability(const Kinematics& k, const PrintParams& p, const Mesh& print) {
  Printability r;
  const MeshReport mr = analyze(print);
  if (!mr.closed_manifold()) r.problems.push_back("the print is not a closed manifold: " + mr.summary());
  if (mr.components != 1) r.problems.push_back("the print is in " + std::to_string(mr.components) + " pieces");
  const Vec3 size = mr.bbox.max - mr.bbox.min;
  if (size.x > p.bed[0] + 1e-6 || size.y > p.bed[1] + 1e-6 || size.z > p.bed[2] + 1e-6)
    r.problems.push_back("the print (" + fmt_len(size.x) + " x " + fmt_len(size.y) + " x " + fmt_len(size.z) +
                         " mm) does not fit the bed (" + fmt_len(p.bed[0]) + " x " + fmt_len(p.bed[1]) + " x " +
                         fmt_len(p.bed[2]) + " mm)");

  // Hinge webs: along each gap's centre line the material must be nothing (a cut) or exactly the
  // web, T_f thick at the top of the print; runs of web are the hinge pieces. Just past the web on
  // both sides there must be body, thicker than the web: a web beside nothing is a flap.
  const double step = 0.05, tol = 1e-3;
  const ZRays rays(print);
  auto body_at = [&](double x, double y) {
    for (auto [z0, z1] : rays.at(x, y))
      if (z0 < p.T - p.T_f - 0.02) return true;
    return false;
  };
  for (const HingeGap& g : hinge_gaps(k, p)) {
    HingeMeasure h;
    h.name = g.name;
    h.y = g.y;
    double thick = 0;
    int samples = 0;
    std::vector<double> lengths;
    std::vector<std::pair<double, double>> flaps;
    bool bad = false;
    for (const HingePiece& piece : g.pieces) {
      double run0 = 0;
      bool in_run = false;
      auto flap = [&](double x) {
        if (!flaps.empty() && x - flaps.back().second < step * 1.5)
          flaps.back().second = x;
        else
          flaps.emplace_back(x, x);
      };
      const int n = static_cast<int>(std::floor((piece.x1 - piece.x0) / step));
      for (int i = 0; i <= n && !bad; ++i) {
        const double x = std::min(piece.x0 + (i + 0.5) * step, piece.x1 - 1e-6);
        const auto iv = rays.at(x, g.y);
        bool web = false;
        if (iv.size() == 1 && std::abs(iv[0].second - p.T) < tol &&
            std::abs(iv[0].second - iv[0].first - p.T_f) < tol) {
          web = true;
          thick += iv[0].second - iv[0].first, samples++;
          if (!body_at(x, g.body_lo) || !body_at(x, g.body_hi)) flap(x);
        } else if (!iv.empty()) {
          double t = 0;
          for (auto [a, b] : iv) t += b - a;
          r.problems.push_back(g.name + ": at x = " + fmt_len(x) + " the hinge gap holds " + fmt_len(t) +
                               " mm of material, not a " + fmt_len(p.T_f) + " mm web at the top");
          bad = true;
        }
        if (web && !in_run) run0 = x - step / 2, in_run = true;
        if (!web && in_run) lengths.push_back(x - step / 2 - run0), in_run = false;
      }
      if (in_run) lengths.push_back(piece.x1 - run0);
    }
    h.pieces = static_cast<int>(lengths.size());
    for (double l : lengths) h.length += l;
    h.shortest = lengths.empty() ? 0 : *std::min_element(lengths.begin(), lengths.end());
    h.thickness = samples ? thick / samples : 0;
    // A run of one or two samples is where a web ends at a body's slanted edge.
    for (auto [x0, x1] : flaps) {
      h.flap += x1 - x0 + step;
      if (x1 - x0 > step * 1.5)
        r.problems.push_back(g.name + ": the hinge web at x [" + fmt_len(x0 - step / 2) + ", " +
                             fmt_len(x1 + step / 2) + "] has no body beside it on one side (a flap)");
    }
    // Pieces shorter than a nozzle cannot be printed as webs (sampling: ± one step).
    for (double l : lengths)
      if (l + step < p.nozzle)
        r.problems.push_back(g.name + ": a hinge piece is " + fmt_len(l) + " mm long (< nozzle " + fmt_len(p.nozzle) +
                             ")");
    r.hinges.push_back(h);
  }

  // Slivers: what the top view's opening by the nozzle width loses (geom/projection.hpp).
  const NarrowParts narrow = narrow_parts(project_up(print), p.nozzle);
  if (narrow.bridges)
    r.problems.push_back("a bridge of material narrower than the nozzle (" + fmt_len(p.nozzle) +
                         " mm) joins parts of the print");
  // A flap is a lost strip longer than five nozzles. Anything else lost is the tip of an acute
  // corner of a trimmed outline: thinner than a nozzle at its point by nature, so counted, not refused.
  for (const NarrowPart& n : narrow.parts) {
    if (n.area < 0.01) continue;  // too small for a slicer to print anything
    // Thinner than 20 µm on average: the STL's float coordinates (half a float step is 4 µm at
    // 50 mm, 8 µm at 100 mm) tilt a steep trimmed wall out by that much, and the top view grows
    // a skin of it along the wall that the exact print does not have and no slicer prints.
    if (n.area < 0.02 * n.length) continue;
    if (n.length < 5 * p.nozzle) {
      r.corner_tips++, r.corner_tip_area += n.area;
      continue;
    }
    r.sliver_area += n.area;
    r.problems.push_back("a strip of material narrower than the nozzle (" + fmt_len(n.area) + " mm², " +
                         fmt_len(n.length) + " mm long, at x [" + fmt_len(n.x0) + ", " + fmt_len(n.x1) + "], y [" +
                         fmt_len(n.y0) + ", " + fmt_len(n.y1) + "])");
  }
  return r;
}

std::string solid_problem(const std::string& what, const MeshReport& r, size_t pieces,
                          const std::array<double, 3>* bed) {
  if (r.triangles == 0) return what + " is empty";
  if (!r.closed_manifold()) return what + " is not a closed manifold: " + r.summary();
  if (r.components != pieces)
    return pieces == 1 ? what + " falls apart into " + std::to_string(r.components) + " pieces"
                       : what + " has " + std::to_string(r.components) + " pieces, expected " + std::to_string(pieces);
  if (std::fabs(r.bbox.min.z) > 1e-4) return what + " does not sit on the bed (z min = " + fmt_len(r.bbox.min.z) + ")";
  if (bed && (r.bbox.max.x - r.bbox.min.x > (*bed)[0] + 1e-6 || r.bbox.max.y - r.bbox.min.y > (*bed)[1] + 1e-6))
    return what + " does not fit the bed (" + fmt_len((*bed)[0]) + " x " + fmt_len((*bed)[1]) + " mm)";
  return "";
}

}  // namespace popup90
