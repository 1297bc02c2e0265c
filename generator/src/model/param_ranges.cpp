#include "popup90/model/param_ranges.hpp"

#include <cmath>

#include "popup90/base/error.hpp"
#include "popup90/model/constraints.hpp"

namespace popup90 {

namespace {

double on_grid(double v) { return std::round(v * 1e6) / 1e6; }

// "" if the design holds with `p` as its print parameters, else the first reason it does not.
std::string problem_at(const Design& d, const PrintParams& p) {
  Design e = d;
  e.print = p;
  try {
    check_print_params(p, "");
  } catch (const Error& err) {
    return err.what();
  }
  const auto v = check_constraints(e, Kinematics(e));
  return v.empty() ? "" : v.front().str();
}

// Walks out from the design's value by `step` while the design holds, at most `below` / `above`.
ParamRange walk(const Design& d, const char* name, double PrintParams::*m, double step, double below, double above,
                bool band) {
  ParamRange r;
  r.step = step;
  const double v0 = d.print.*m;
  for (int dir : {-1, 1}) {
    const double limit = dir < 0 ? below : above;
    double& end = dir < 0 ? r.lo : r.hi;
    std::string& why = dir < 0 ? r.lo_why : r.hi_why;
    end = v0;
    for (int i = 1;; ++i) {
      const double v = on_grid(v0 + dir * i * step);
      if (dir < 0 ? v < limit - 1e-9 : v > limit + 1e-9) break;  // the band's end (why: below)
      PrintParams p = d.print;
      p.*m = v;
      if (const std::string bad = problem_at(d, p); !bad.empty()) {
        why = "at " + fmt_len(v) + " the design breaks a constraint (" + bad + ")";
        break;
      }
      end = v;
    }
  }
  const std::string end_why = band ? std::string("this file's decisions (trimming, islands, strips) were taken at ") +
                                         name + " = " + fmt_len(v0) + " and made to hold from " + fmt_len(r.lo) +
                                         " to " + fmt_len(r.hi) + "; popup90 generate -D " + name +
                                         "=... takes them again at another value"
                                   : "the end of the slider";
  for (std::string* why : {&r.lo_why, &r.hi_why})
    if (why->empty()) *why = end_why;
  return r;
}

}  // namespace

std::vector<double> ParamRange::values() const {
  std::vector<double> v;
  for (int i = 0; lo + i * step <= hi + 1e-9; ++i) v.push_back(on_grid(lo + i * step));
  return v;
}

ParamRanges param_ranges(const Design& d, bool has_target) {
  const PrintParams& p = d.print;
  ParamRanges r;
  if (has_target) {
    r.T = walk(d, "T", &PrintParams::T, 0.1, p.T - 0.2, p.T + 0.2, true);
    r.T_f = walk(d, "T_f", &PrintParams::T_f, 0.05, p.T_f - 0.1, p.T_f + 0.1, true);
    r.g = walk(d, "g", &PrintParams::g, 0.05, p.g - 0.1, p.g + 0.1, true);
    r.g_f = walk(d, "g_f", &PrintParams::g_f, 0.05, p.g_f - 0.1, p.g_f + 0.1, true);
  } else {
    r.T = walk(d, "T", &PrintParams::T, 0.1, 0.6, 5, false);
    r.T_f = walk(d, "T_f", &PrintParams::T_f, 0.05, 0.05, 1, false);
    r.g = walk(d, "g", &PrintParams::g, 0.05, 0.1, 2, false);
    r.g_f = walk(d, "g_f", &PrintParams::g_f, 0.05, 0.1, 2, false);
  }
  return r;
}

std::vector<PrintParams> range_corners(const PrintParams& design, const ParamRanges& r) {
  std::vector<PrintParams> out;
  for (const bool T_lo : {true, false})
    for (const bool g_lo : {true, false}) {
      PrintParams p = design;
      p.T = T_lo ? r.T.lo : r.T.hi, p.T_f = T_lo ? r.T_f.lo : r.T_f.hi;
      p.g = g_lo ? r.g.lo : r.g.hi, p.g_f = g_lo ? r.g_f.lo : r.g_f.hi;
      out.push_back(p);
    }
  return out;
}

}  // namespace popup90
