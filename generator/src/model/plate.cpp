// The hinge test plate's layout and what makes one printable (plate.hpp).
#include "popup90/model/plate.hpp"

#include <algorithm>
#include <cmath>

#include "popup90/base/error.hpp"

namespace popup90 {

namespace {
constexpr size_t kMaxValues = 12;  // per sweep: a plate is one print, not a batch
}  // namespace

std::vector<double> Sweep::values() const {
  if (!(step > 0)) return {from};
  std::vector<double> v;
  for (size_t i = 0; from + i * step <= to + step / 1000 && v.size() <= kMaxValues; ++i) v.push_back(from + i * step);
  return v;
}

Sweep parse_sweep(const std::string& text, const std::string& option) {
  const std::string usage = option + " " + text + ": expected FROM:STEP:TO (e.g. 1:0.5:3) or one value, in mm";
  std::vector<double> parts;
  size_t start = 0;
  while (true) {
    const size_t colon = text.find(':', start);
    const std::string part = text.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    try {
      size_t used = 0;
      const double v = std::stod(part, &used);
      if (used != part.size() || !std::isfinite(v)) throw std::invalid_argument(part);
      parts.push_back(v);
    } catch (const std::exception&) {
      throw Error(usage);
    }
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  Sweep s;
  if (parts.size() == 1)
    s = {parts[0], 0, parts[0]};
  else if (parts.size() == 3)
    s = {parts[0], parts[1], parts[2]};
  else
    throw Error(usage);
  if (!(s.from > 0) || s.from > 100 || s.to > 100)
    throw Error(option + " " + text + ": values must be lengths in (0, 100] mm");
  if (s.step < 0 || (parts.size() == 3 && (!(s.step > 0) || s.to < s.from)))
    throw Error(option + " " + text + ": need FROM <= TO and a STEP > 0");
  if (s.values().size() > kMaxValues)
    throw Error(option + " " + text + ": more than " + std::to_string(kMaxValues) + " values; use a larger step");
  return s;
}

size_t Plate::pieces() const { return T.values().size() * g_f.values().size() + 2; }

std::array<double, 2> Plate::size() const {
  const auto Ts = T.values(), gs = g_f.values();
  const double g_max = std::max(*std::max_element(gs.begin(), gs.end()), fixed.g_f);
  const double row = 2 * patch_length + g_max + spacing, col = piece_width + spacing;
  return {std::max<double>(gs.size(), 2) * col - spacing, (Ts.size() + 1) * row - spacing};
}

void check_plate(const Plate& p) {
  const PrintParams& f = p.fixed;
  const auto Ts = p.T.values();
  // Every value a piece is printed with is one popup90 would print a pop-up with.
  for (const auto& [name, v] : print_values(f))
    if (const std::string why = print_value_problem(name, v); !why.empty() && name != "nozzle")
      throw Error((name == "T" ? "--piece-T" : name == "g_f" ? "--piece-g_f" : "--" + name) + ": " + why);
  for (double t : Ts)
    if (const std::string why = print_value_problem("T", t); !why.empty()) throw Error("--T: " + why);
  for (double g : p.g_f.values())
    if (const std::string why = print_value_problem("g_f", g); !why.empty()) throw Error("--g_f: " + why);
  const double T_min = std::min(*std::min_element(Ts.begin(), Ts.end()), f.T);
  if (!(f.T_f > 0) || f.T_f >= T_min)
    throw Error("T_f = " + fmt_short(f.T_f) + " must be between 0 and the thinnest T, " + fmt_short(T_min));
  if (!(f.g > 0) || !(f.g_f > 0)) throw Error("g and g_f must be > 0");
  if (kFlapMargin <= f.g + 0.4)
    throw Error("g = " + fmt_short(f.g) + " leaves no frame around the flap of the g-gap piece (g < 3.6)");
  if (p.piece_width < 16 || p.patch_length < 8)
    throw Error("pieces need a width of at least 16 mm and patches a length of at least 8 mm (labels and the flap)");
  if (p.spacing < 1) throw Error("the pieces need at least 1 mm between them");
  if (p.label_height < 0 || p.label_height > 1.5) throw Error("the label height must be in [0, 1.5] mm");
  const auto s = p.size();
  if (s[0] > f.bed[0] || s[1] > f.bed[1])
    throw Error("the plate (" + fmt_short(s[0]) + " x " + fmt_short(s[1]) + " mm) does not fit the bed (" +
                fmt_short(f.bed[0]) + " x " + fmt_short(f.bed[1]) +
                " mm): sweep fewer values, or make the pieces smaller (--width, --length)");
}

}  // namespace popup90
