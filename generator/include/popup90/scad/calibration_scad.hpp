// calibrate.scad: the hinge test plate as parametric OpenSCAD (templates/calibrate.scad.mustache,
// the same scad_lib modules as a pop-up), with a content hash like every generated file.
#pragma once
#include <string>

#include "popup90/model/plate.hpp"

namespace popup90 {

std::string emit_calibration_scad(const Plate& p);

}  // namespace popup90
