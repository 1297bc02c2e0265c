// PrusaSlicer's CLI on a print STL: G-code with popup90's TPU settings (templates/prusaslicer-tpu.ini),
// its print-time and filament estimates, and what it says about the mesh.
#pragma once
#include <string>
#include <vector>

#include "popup90/base/process.hpp"
#include "popup90/products/report.hpp"

namespace popup90 {

// prusa-slicer from $POPUP90_PRUSA_SLICER (Error if that is not an executable) or PATH; "" when absent.
std::string find_prusa_slicer();

struct SliceRun {
  SliceEstimate estimate;
  bool manifold = false;              // PrusaSlicer's --info on the STL
  std::vector<std::string> problems;  // lines of its output that mention errors, warnings or repairs
  std::string log;
};

// Slices `stl` into `gcode` (written through a temporary file and a rename). Throws Error when
// the slicer is missing, fails, runs beyond `timeout` seconds or writes G-code without moves or
// without its print-time and filament estimates.
SliceRun slice_with_prusa(const std::string& stl, const std::string& gcode, double timeout = kDefaultToolTimeout);

}  // namespace popup90
