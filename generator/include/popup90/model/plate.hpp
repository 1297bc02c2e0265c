// The hinge test plate of `popup90 calibrate`: the experiment of paper §3.2 (Fig. 5) as one
// print. One piece per (T, g_f) pair of two sweeps, each two patches joined by a concave hinge web
// exactly as popup90 builds it, plus one convex-fold piece and one g-gap flap; every piece is
// labelled with its values. Written as parametric OpenSCAD (templates/calibrate.scad.mustache,
// the same scad_lib modules as a pop-up) and rendered with the openscad CLI (text needs it).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "popup90/model/design.hpp"

namespace popup90 {

// calibrate.scad's flap_margin: the g-gap flap's distance from the sides of its piece.
constexpr double kFlapMargin = 4;

struct Sweep {
  double from = 0, step = 0, to = 0;  // step 0: the single value `from`
  // from, from + step, ... up to `to` (included within a thousandth of a step), as calibrate.scad counts.
  std::vector<double> values() const;
};
// "FROM:STEP:TO" or one value "V"; Error naming `option` otherwise (or for more than 12 values).
Sweep parse_sweep(const std::string& text, const std::string& option);

struct Plate {
  Sweep T{1, 0.5, 3};        // patch thicknesses, one row each
  Sweep g_f{0.1, 0.2, 0.7};  // hinge gaps, one column each
  PrintParams fixed;         // T_f of every piece; T, g_f, g of the convex and g-gap pieces; bed
  double piece_width = 24;   // along the fold
  double patch_length = 14;  // each patch, across the fold
  double spacing = 4;
  double label_height = 0.4;           // embossed; 0: no labels
  size_t pieces() const;               // concave pieces + convex + g-gap
  std::array<double, 2> size() const;  // extent of the plate in x and y, as calibrate.scad lays it out
};
// Error for a plate that cannot be printed: T_f not below every T, a plate larger than the bed, ...
void check_plate(const Plate& p);

}  // namespace popup90
