// The flat pattern as SVG, to scale in mm: cut lines (the outline of the print's material, seen
// from above) and folds, valley (concave and base folds) and mountain (convex) in distinct styles.
// Also usable to laser-cut a paper version of a planar design.
#pragma once
#include <string>

#include "popup90/geom/mesh.hpp"
#include "popup90/model/constraints.hpp"
#include "popup90/model/kinematics.hpp"

namespace popup90 {

std::string flat_pattern_svg(const Kinematics& k, const PrintParams& p, const Mesh& print);

}  // namespace popup90
