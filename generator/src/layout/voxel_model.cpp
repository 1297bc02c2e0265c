// The voxel model of automatic layout (voxel_model.hpp).
#include "voxel_model.hpp"

#include <algorithm>
#include <cmath>

#include "popup90/geom/coverage.hpp"

namespace popup90::layout {

Model build_model(const Design& d, const Mesh& target, const Options& o) {
  Model m;
  const double U = d.base.width, H = d.base.height, D = d.base.depth;
  m.h = o.voxel > 0 ? o.voxel : std::max(0.5, std::max({U, H, D}) / 150);
  const double h = m.h;
  m.nx = int(std::ceil(U / h)), m.nj = int(std::ceil(H / h)), m.nk = int(std::ceil(D / h));
  // One more layer of cells below the floor and behind the wall: the target reaches past both
  // (the base fold runs through it), and a hinge there is inside it only if it does.
  const VoxelGrid g = voxelize(target, Vec3(0, -m.nk * h, -h), h, m.nx, m.nk + 1, m.nj + 1);
  auto ext = [&](int i, int j, int k) {  // j, k from -1
    return i >= 0 && i < m.nx && j >= -1 && j < m.nj && k >= -1 && k < m.nk && g.at(i, m.nk - 1 - k, j + 1);
  };
  m.full.assign(size_t(m.nx) * m.nj * m.nk, 0);
  m.deep.assign(m.full.size(), 0);
  for (int i = 0; i < m.nx; ++i)
    for (int j = 0; j < m.nj; ++j)
      for (int k = 0; k < m.nk; ++k) {
        const size_t q = m.cell(i, j, k);
        m.full[q] = ext(i, j, k);
        const bool core = ext(i, j, k) && ext(i - 1, j, k) && ext(i + 1, j, k) && ext(i, j - 1, k) && ext(i, j, k - 1);
        const bool above = ext(i, j + 1, k), front = ext(i, j, k + 1);
        m.deep[q] = uint8_t(core ? (front ? 1 : 0) | (above ? 2 : 0) | 4 : 0);
      }
  // Front-visible samples per cell.
  std::vector<float>& w = m.w;
  w.assign(m.full.size(), 0);
  const Box3 base{{0, -D, 0}, {U, 0, H}};
  for (const SurfaceSample& s : surface_samples(target, base, o.samples, o.seed)) {
    if (!s.front) continue;
    const int i = std::clamp(int(s.p.x / h), 0, m.nx - 1), j = std::clamp(int(s.p.z / h), 0, m.nj - 1);
    const int k = std::clamp(int(-s.p.y / h), 0, m.nk - 1);
    w[m.cell(i, j, k)] += 1;
    m.weight += 1;
  }
  // A run from the plane: its full cells and the cell past its end (where the surface is).
  // runs(n, full, weight, first): run[u] for u from n - 1 down to 0, and the first full u met.
  std::vector<float> run(std::max(m.nj, m.nk) + 1);
  auto runs = [&](int n, auto full, auto weight, int& first) {
    float acc = 0;
    for (int u = n - 1; u >= 0; --u) {
      if (!full(u)) {
        run[u] = 0, acc = weight(u);
        continue;
      }
      if (first < 0) first = u;
      acc += weight(u);
      run[u] = acc;
    }
  };
  m.pv.assign(size_t(m.nx) * m.nk * (m.nj + 1), 0);
  m.ph.assign(size_t(m.nx) * m.nj * (m.nk + 1), 0);
  m.front.assign(size_t(m.nx) * m.nj, -1);
  m.top.assign(size_t(m.nx) * m.nk, -1);
  for (int i = 0; i < m.nx; ++i) {
    for (int j = 0; j < m.nj; ++j) {  // V: from depth k forward
      runs(
          m.nk, [&](int k) { return m.at(i, j, k); }, [&](int k) { return w[m.cell(i, j, k)]; },
          m.front[size_t(i) * m.nj + j]);
      for (int k = 0; k < m.nk; ++k) {
        const size_t q = (size_t(i) * m.nk + k) * (m.nj + 1) + j;
        m.pv[q + 1] = m.pv[q] + run[k];
      }
    }
    for (int k = 0; k < m.nk; ++k) {  // H: from height j up
      runs(
          m.nj, [&](int j) { return m.at(i, j, k); }, [&](int j) { return w[m.cell(i, j, k)]; },
          m.top[size_t(i) * m.nk + k]);
      for (int j = 0; j < m.nj; ++j) {
        const size_t q = (size_t(i) * m.nj + j) * (m.nk + 1) + k;
        m.ph[q + 1] = m.ph[q] + run[j];
      }
    }
  }
  return m;
}

}  // namespace popup90::layout
