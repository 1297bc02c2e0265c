// The voxel model of automatic layout (auto_layout.hpp), shared by the search and the bound.
//
// Cells: i along x from the base's left end, j up from the floor, k forward from the wall (depth),
// all h wide. A V plane at depth k lies between cells k-1 and k; its relief is what of the target
// lies in front of it (cells k, k+1, ...) in the rows of its band; an H plane at height j lies
// between rows j-1 and j, its relief above it. A relief is counted only where it touches its plane
// along the row (column) it follows: the builder removes pieces not connected to the hinge, and a
// run from the plane is what surely is connected.
#pragma once
#include <cstdint>
#include <vector>

#include "popup90/layout/auto_layout.hpp"

namespace popup90::layout {

struct Model {
  double h = 1;
  int nx = 0, nj = 0, nk = 0;
  std::vector<uint8_t> full;  // [(i * nj + j) * nk + k]
  // Where a hinge surely meets the target: the cell full, and its neighbours but the one across
  // the patch's visible face (an H patch's top may lie in the target's top face, a V patch's
  // front in its front face): bit 1 for H hinges (not above), 2 for V hinges (not in front),
  // 4 for convex folds (neither).
  std::vector<uint8_t> deep;
  std::vector<float> pv;   // [(i * nk + k) * (nj + 1) + j]: weight of V reliefs at depth k, rows < j
  std::vector<float> ph;   // [(i * nj + j) * (nk + 1) + k]: weight of H reliefs at height j, depths < k
  std::vector<int> front;  // [i * nj + j]: the front-most full cell of the row (-1: none)
  std::vector<int> top;    // [i * nk + k]: the top full cell of the column (-1: none)
  std::vector<float> w;    // front-visible samples per cell
  double weight = 0;       // front-visible samples in the base

  bool in_grid(int i, int j, int k) const { return i >= 0 && j >= 0 && k >= 0 && i < nx && j < nj && k < nk; }
  size_t cell(int i, int j, int k) const { return (size_t(i) * nj + j) * nk + k; }
  bool at(int i, int j, int k) const { return in_grid(i, j, k) && full[cell(i, j, k)]; }
  bool inside(int i, int j, int k, uint8_t bit) const { return in_grid(i, j, k) && (deep[cell(i, j, k)] & bit); }
  // The V relief weight of column i at depth k over rows [j0, j1).
  float v_gain(int i, int k, int j0, int j1) const {
    const float* p = &pv[(size_t(i) * nk + k) * (nj + 1)];
    return p[j1] - p[j0];
  }
  float h_gain(int i, int j, int k0, int k1) const {
    const float* p = &ph[(size_t(i) * nj + j) * (nk + 1)];
    return p[k1] - p[k0];
  }
};

Model build_model(const Design& d, const Mesh& target, const Options& o);

// The per-slab optimal staircase's front coverage (staircase_bound.cpp): no tree whose reliefs are
// at most `relief_mm` deep covers more of the model's samples, counting a sample within
// `tolerance_mm` of a patch `slab_mm` thick as covered.
double staircase_bound(const Model& m, double relief_mm, double tolerance_mm, double slab_mm);

}  // namespace popup90::layout
