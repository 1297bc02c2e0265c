// The print parameter values a generated .scad offers (its Customizer sliders) and accepts (an
// assert stops a render outside them), each changed alone from the design's value.
#pragma once
#include <string>
#include <vector>

#include "popup90/model/design.hpp"
#include "popup90/model/kinematics.hpp"

namespace popup90 {

struct ParamRange {
  double lo = 0, step = 0, hi = 0;     // the slider: lo, lo + step, ..., hi (the design's value among them)
  std::string lo_why, hi_why;          // why the range stops there, for the assert's message
  std::vector<double> values() const;  // lo, lo + step, ..., hi (on a 1e-6 mm grid)
};

struct ParamRanges {
  ParamRange T, T_f, g, g_f;
};

// Without a target every length is an expression of the parameters, so the range is the whole
// slider ([0.6:0.1:5] for T ...). With one, the builder's decisions (trimming, islands, filled
// holes) are taken at the design's values and made to hold in a band around them (T ± 0.2 mm,
// the others ± 0.1 mm). Either way a range stops before the first slider value, going out from the
// design's value, at which a design constraint (popup90 check) fails.
ParamRanges param_ranges(const Design& d, bool has_target);

// The corners of the ranges: every parameter at its low end, T and T_f low with g and g_f
// high, the reverse, and every one at its high end (the other print values from `design`).
std::vector<PrintParams> range_corners(const PrintParams& design, const ParamRanges& r);

}  // namespace popup90
