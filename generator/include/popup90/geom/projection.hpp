// The shadow of a closed mesh on z = 0, shared by the outline cut-outs and the flat pattern.
#pragma once
#include <array>
#include <utility>
#include <vector>

#include "popup90/geom/mesh.hpp"

namespace popup90 {

using Ring = std::vector<std::array<double, 2>>;

// Union of the mesh's upward-facing triangles projected onto z = 0 (for a closed solid that is its
// whole shadow), computed with Clipper on a 1e-6 mm grid: outer rings counter-clockwise, holes
// clockwise. Points closer than `clean` mm to their neighbours are dropped.
std::vector<Ring> project_up(const Mesh& m, double clean = 0);

constexpr double kClipperUnitsPerMm = 1e6;

// The x intervals (merged) where the shadow `rings` covers the strip x [x0, x1] × y [y0, y1].
std::vector<std::pair<double, double>> x_cover_in_strip(const std::vector<Ring>& rings, double x0, double x1, double y0,
                                                        double y1);

}  // namespace popup90
