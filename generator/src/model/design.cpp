// The design's vocabulary (design.hpp): fold kinds, print parameters by name and their ranges, the
// length grid.
#include "popup90/model/design.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "popup90/base/error.hpp"

namespace popup90 {

double height_in_base(const Box3& t, const Base& b) {
  return std::clamp(t.max.z, 0.0, b.height) - std::clamp(t.min.z, 0.0, b.height);
}

bool valid_up_axis(const std::string& up) { return std::find(kUpAxes.begin(), kUpAxes.end(), up) != kUpAxes.end(); }

const char* to_string(FoldKind k) {
  switch (k) {
    case FoldKind::base:
      return "base";
    case FoldKind::vertical:
      return "vertical";
    case FoldKind::horizontal:
      return "horizontal";
  }
  return "?";
}

const Component* Design::find(int id) const {
  for (const auto& c : components)
    if (c.id == id) return &c;
  return nullptr;
}

const std::vector<std::string>& print_param_names() {
  static const std::vector<std::string> names{"T", "T_f", "g", "g_f", "nozzle"};
  return names;
}

namespace {
template <class P>  // PrintParams or const PrintParams
auto print_param(P& p, const std::string& name) -> decltype(&p.T) {
  if (name == "T") return &p.T;
  if (name == "T_f") return &p.T_f;
  if (name == "g") return &p.g;
  if (name == "g_f") return &p.g_f;
  if (name == "nozzle") return &p.nozzle;
  return nullptr;
}
}  // namespace

std::map<std::string, double> print_values(const PrintParams& p) {
  std::map<std::string, double> v;
  for (const auto& n : print_param_names()) v[n] = *print_param(p, n);
  return v;
}

void set_print_values(PrintParams& p, const std::map<std::string, double>& values) {
  for (const auto& [n, v] : values)
    if (double* x = print_param(p, n)) *x = v;
}

namespace {
struct Range {
  double min, max;
  const char* what;
};
const std::map<std::string, Range>& ranges() {
  static const std::map<std::string, Range> r{{"T", {0.2, 20, "patch thickness"}},
                                              {"T_f", {0.05, 10, "hinge web thickness"}},
                                              {"g", {0.05, 20, "gap between patches that are not hinged"}},
                                              {"g_f", {0.05, 20, "hinge gap"}},
                                              {"nozzle", {0.1, 3, "nozzle diameter"}}};
  return r;
}
}  // namespace

std::string print_value_problem(const std::string& name, double v) {
  const auto it = ranges().find(name);
  if (it == ranges().end()) return "";
  const Range& r = it->second;
  if (!std::isfinite(v)) return "must be a finite number of mm (the " + std::string(r.what) + ")";
  if (v < r.min)
    return fmt_exact(v) + " mm is below " + fmt_exact(r.min) + " mm, the smallest " + r.what + " popup90 makes";
  if (v > r.max)
    return fmt_exact(v) + " mm is above " + fmt_exact(r.max) + " mm, the largest " + r.what + " popup90 makes";
  return "";
}

void check_print_params(const PrintParams& p, const std::string& where) {
  for (const auto& [name, v] : print_values(p))
    if (const std::string why = print_value_problem(name, v); !why.empty()) throw Error(where + name + ": " + why);
  if (p.T_f >= p.T)
    throw Error(where + "T_f = " + fmt_len(p.T_f) + " must be less than T = " + fmt_len(p.T) +
                " (the hinge web is the top of the patch)");
}

double quantize(double v) { return std::round(v * kLengthGrid) / kLengthGrid; }

}  // namespace popup90
