#include "popup90/geom/coverage.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_map>

namespace popup90 {

namespace {

using Tri = std::array<Vec3, 3>;

Tri corners(const Mesh& m, const std::array<uint32_t, 3>& t) {
  return {m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]};
}

// The point of triangle t closest to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_on(const Tri& t, const Vec3& p) {
  const Vec3 &a = t[0], &b = t[1], &c = t[2];
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double den = 1 / (va + vb + vc);
  return a + ab * (vb * den) + ac * (vc * den);
}

// The y where triangle t meets the line through (x, z) parallel to y (NaN: it does not).
double y_at(const Tri& t, double x, double z) {
  const double x0 = t[0].x, z0 = t[0].z;
  const double ux = t[1].x - x0, uz = t[1].z - z0, vx = t[2].x - x0, vz = t[2].z - z0;
  const double det = ux * vz - uz * vx;
  if (std::abs(det) < 1e-12) return NAN;  // the triangle stands along y: a ray grazes it
  const double px = x - x0, pz = z - z0;
  const double s = (px * vz - pz * vx) / det, r = (ux * pz - uz * px) / det;
  // Strictly inside: a ray along a face's edge (a box's top, seen from its front) grazes it.
  const double e = 1e-9;
  if (s <= e || r <= e || s + r >= 1 - e) return NAN;
  return t[0].y + s * (t[1].y - t[0].y) + r * (t[2].y - t[0].y);
}

// Triangles binned by the cells of a uniform grid their bounding boxes overlap (sparse).
class Grid {
 public:
  Grid(double cell, bool flat) : cell_(cell), flat_(flat) {}
  void add(const Tri& t, uint32_t id) {
    Vec3 lo = glm::min(t[0], glm::min(t[1], t[2])), hi = glm::max(t[0], glm::max(t[1], t[2]));
    const auto a = index(lo), b = index(hi);
    for (int64_t i = a[0]; i <= b[0]; ++i)
      for (int64_t j = a[1]; j <= b[1]; ++j)
        for (int64_t k = a[2]; k <= b[2]; ++k) cells_[key(i, j, k)].push_back(id);
  }
  // Triangles whose cells overlap the box [lo, hi], each at most once (in `out`, cleared).
  void near(const Vec3& lo, const Vec3& hi, std::vector<uint32_t>& out) const {
    out.clear();
    const auto a = index(lo), b = index(hi);
    for (int64_t i = a[0]; i <= b[0]; ++i)
      for (int64_t j = a[1]; j <= b[1]; ++j)
        for (int64_t k = a[2]; k <= b[2]; ++k)
          if (auto it = cells_.find(key(i, j, k)); it != cells_.end())
            out.insert(out.end(), it->second.begin(), it->second.end());
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

 private:
  std::array<int64_t, 3> index(const Vec3& p) const {
    return {int64_t(std::floor(p.x / cell_)), flat_ ? 0 : int64_t(std::floor(p.y / cell_)),
            int64_t(std::floor(p.z / cell_))};
  }
  static uint64_t key(int64_t i, int64_t j, int64_t k) {
    return (uint64_t(i + (1 << 20)) << 42) ^ (uint64_t(j + (1 << 20)) << 21) ^ uint64_t(k + (1 << 20));
  }
  double cell_;
  bool flat_;  // cells are columns along y (for rays toward -y)
  std::unordered_map<uint64_t, std::vector<uint32_t>> cells_;
};

}  // namespace

std::vector<SurfaceSample> surface_samples(const Mesh& target, const Box3& base, size_t samples, uint64_t seed,
                                           size_t* drawn) {
  std::vector<SurfaceSample> out;
  if (drawn) *drawn = 0;
  std::vector<double> area(target.triangles.size());
  double total = 0;
  for (size_t i = 0; i < area.size(); ++i) {
    const Tri t = corners(target, target.triangles[i]);
    total += 0.5 * glm::length(glm::cross(t[1] - t[0], t[2] - t[0]));
    area[i] = total;
  }
  if (total <= 0) return out;
  if (drawn) *drawn = samples;
  // Rays toward -y meet the triangles binned by their x-z extent; cells of about 1/100 of it.
  const double span = std::max(base.max.x - base.min.x, base.max.z - base.min.z);
  Grid rays(std::max(span / 100, 0.25), true);
  for (size_t i = 0; i < target.triangles.size(); ++i) rays.add(corners(target, target.triangles[i]), uint32_t(i));
  // Uniform doubles from the raw 64-bit stream: the same on every standard library.
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return double(rng() >> 11) * 0x1.0p-53; };
  std::vector<uint32_t> cand;
  for (size_t k = 0; k < samples; ++k) {
    const size_t i =
        std::min(size_t(std::upper_bound(area.begin(), area.end(), uniform() * total) - area.begin()), area.size() - 1);
    const Tri t = corners(target, target.triangles[i]);
    const double s = std::sqrt(uniform()), u = uniform();
    const Vec3 p = t[0] * (1 - s) + t[1] * (s * (1 - u)) + t[2] * (s * u);
    const double e = 1e-9;
    if (p.x < base.min.x - e || p.x > base.max.x + e || p.y < base.min.y - e || p.y > base.max.y + e ||
        p.z < base.min.z - e || p.z > base.max.z + e)
      continue;
    // Seen from the front: facing it (a face along y, as a box's side, is seen edge-on) and not
    // hidden by the target's other parts.
    const Vec3 n = glm::cross(t[1] - t[0], t[2] - t[0]);
    bool front = n.y < -1e-6 * glm::length(n);
    if (front) {
      rays.near(p, p, cand);
      for (const uint32_t j : cand) {
        if (j == i) continue;
        const double y = y_at(corners(target, target.triangles[j]), p.x, p.z);
        if (y < p.y - 1e-4) {  // NaN compares false
          front = false;
          break;
        }
      }
    }
    out.push_back({p, front, uint32_t(i)});
  }
  return out;
}

SurfaceCoverage surface_coverage(const Mesh& target, const std::vector<const Mesh*>& popup, const Box3& base,
                                 double within, size_t samples, uint64_t seed) {
  SurfaceCoverage r;
  r.within = within;
  std::vector<Tri> tris;
  for (const Mesh* m : popup)
    for (const auto& t : m->triangles) tris.push_back(corners(*m, t));
  Grid close(std::max(2 * within, 0.5), false);
  for (size_t i = 0; i < tris.size(); ++i) close.add(tris[i], uint32_t(i));
  std::vector<uint32_t> cand;
  for (const SurfaceSample& s : surface_samples(target, base, samples, seed, &r.samples)) {
    ++r.in_base;
    bool covered = false;
    close.near(s.p - Vec3(within), s.p + Vec3(within), cand);
    for (const uint32_t j : cand) {
      const Vec3 q = closest_on(tris[j], s.p);
      if (glm::dot(q - s.p, q - s.p) <= within * within) {
        covered = true;
        break;
      }
    }
    r.covered += covered;
    r.front += s.front;
    r.front_covered += s.front && covered;
  }
  return r;
}

}  // namespace popup90
