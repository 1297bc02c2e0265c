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

// The union of `rings` (any orientation, overlapping) as its outer boundaries, counter-clockwise:
// holes of the union are filled.
std::vector<Ring> filled_union(const std::vector<Ring>& rings);

// The x intervals (merged) where the shadow `rings` covers the strip x [x0, x1] × y [y0, y1].
std::vector<std::pair<double, double>> x_cover_in_strip(const std::vector<Ring>& rings, double x0, double x1, double y0,
                                                        double y1);
// The rest of [x0, x1]: the x intervals where the shadow has no point in the strip.
std::vector<std::pair<double, double>> x_clear_in_strip(const std::vector<Ring>& rings, double x0, double x1, double y0,
                                                        double y1);

// A top view is cleaned before it is measured, as a slicer cleans each slice: hairs thinner than
// twice kSliceHair and cracks narrower than twice kSliceClosing (PrusaSlicer's
// slice_closing_radius) are no material and no gap of the print (mm).
constexpr double kSliceHair = 0.005;
constexpr double kSliceClosing = 0.049;

// What of a top view (rings as project_up gives them, of one solid or several, overlapping) is narrower than `width`:
// the parts its morphological opening (shrunk by half the width, grown back, mitred, so square and obtuse corners come
// back whole) loses. The builder cuts them away; the printability check measures what is left of them in a print.
struct NarrowPart {
  Ring ring;               // outer boundary, counter-clockwise
  bool has_holes = false;  // encloses material the opening keeps (not cut as a polygon)
  double area = 0;         // mm²
  double length = 0;       // longer side of its bounding box (mm)
  double x0, x1, y0, y1;   // its bounding box
};
struct NarrowParts {
  std::vector<NarrowPart> parts;
  std::vector<Ring> opened;  // what the opening keeps: outer rings counter-clockwise, holes clockwise
  bool bridges = false;      // the opening falls into more pieces than the view: a narrow part joined them
};
NarrowParts narrow_parts(const std::vector<Ring>& top, double width);

}  // namespace popup90
