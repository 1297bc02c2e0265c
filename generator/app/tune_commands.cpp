// popup90 calibrate and popup90 profile: tune T, T_f, g, g_f for a printer and filament (paper
// §3.2: "these should be tuned depending on the printer device and materials").
#include <cstdio>

#include "commands.hpp"
#include "popup90/base/error.hpp"
#include "popup90/model/profiles.hpp"
#include "popup90/pipeline/calibrate.hpp"
#include "popup90/pipeline/pipeline.hpp"

namespace popup90::cli {

void apply_named_profile(const std::string& name, std::map<std::string, double>& overrides) {
  if (name.empty()) return;
  const Profile p = find_profile(name);
  apply_profile(p, overrides);
  std::fprintf(stderr, "popup90: profile %s: %s\n", p.name.c_str(), p.summary().c_str());
}

std::map<std::string, double> overrides_of(const std::vector<std::string>& defines, const std::string& profile) {
  std::map<std::string, double> o;
  for (const auto& d : defines) parse_define(d, o);
  apply_named_profile(profile, o);
  return o;
}

std::vector<Profile> parameter_set_profiles() {
  std::string warning;
  std::vector<Profile> all = profiles_for_parameter_sets(&warning);
  if (!warning.empty())
    std::fprintf(stderr, "popup90: warning: %s; the Customizer's parameter sets list only the design's values\n",
                 warning.c_str());
  return all;
}

std::string terminal_text(const std::string& s) {
  std::string m;
  for (unsigned char c : s) {
    if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      m += b;
    } else {
      m += static_cast<char>(c);
    }
  }
  return m;
}

void print_error(const std::string& message) {
  const std::string m = "popup90: " + terminal_text(message) + "\n";
  std::fwrite(m.data(), 1, m.size(), stderr);
}

int calibrate(const CalibrateArgs& a) {
  Plate plate;
  plate.T = parse_sweep(a.T, "--T");
  plate.g_f = parse_sweep(a.g_f, "--g_f");
  std::map<std::string, double> v;  // the fixed parameters: options, then the profile, then defaults
  if (a.T_f) v["T_f"] = *a.T_f;
  if (a.g) v["g"] = *a.g;
  if (a.piece_T) v["T"] = *a.piece_T;
  if (a.piece_g_f) v["g_f"] = *a.piece_g_f;
  apply_named_profile(a.profile, v);
  v.erase("nozzle");  // a profile's nozzle is no parameter of the plate
  for (const auto& [k, x] : v)
    if (!(x > 0)) throw Error("--" + k + " must be > 0");
  PrintParams& f = plate.fixed;
  set_print_values(f, v);
  if (!a.bed.empty()) {
    double x = 0, y = 0;
    char end = 0;
    if (std::sscanf(a.bed.c_str(), "%lf,%lf%c", &x, &y, &end) != 2 || !(x > 0) || !(y > 0))
      throw Error("--bed " + a.bed + ": expected X,Y in mm, e.g. 220,220");
    f.bed[0] = x, f.bed[1] = y;
  }
  plate.piece_width = a.width;
  plate.patch_length = a.length;
  plate.label_height = a.label;
  CalibrateOptions o;
  o.out_dir = a.out;
  o.openscad = a.openscad;
  o.profiles = parameter_set_profiles();
  o.timeout = a.timeout;
  o.force = a.force;
  o.preview = a.preview;
  o.slice = a.slice;
  o.progress = !a.quiet;
  const CalibrateResult r = calibrate(plate, o);
  const auto size = plate.size();
  const auto Ts = plate.T.values(), gs = plate.g_f.values();
  std::printf(
      "wrote %s: %zu pieces on a %s x %s mm plate: %zu x %zu concave folds (T %s..%s, g_f %s..%s, T_f %s), "
      "a convex fold and a g-gap flap (T %s, g_f %s, g %s); volume %.0f mm3 (%s: %.1f s)\n",
      r.stl.c_str(), r.report.components, fmt_short(size[0]).c_str(), fmt_short(size[1]).c_str(), Ts.size(), gs.size(),
      fmt_short(Ts.front()).c_str(), fmt_short(Ts.back()).c_str(), fmt_short(gs.front()).c_str(),
      fmt_short(gs.back()).c_str(), fmt_short(f.T_f).c_str(), fmt_short(f.T).c_str(), fmt_short(f.g_f).c_str(),
      fmt_short(f.g).c_str(), r.report.volume, r.openscad_version.c_str(), r.seconds);
  std::printf("wrote %s (Customizer parameter sets: calibrate.json)%s%s\n", r.scad.c_str(), r.png.empty() ? "" : ", ",
              r.png.c_str());
  if (r.slice) {
    const SliceEstimate& e = r.slice->estimate;
    std::printf("wrote %s: %s, %.1f g of filament (%s)\n", e.gcode.c_str(), e.time.c_str(), e.filament_g,
                e.slicer.c_str());
    for (const auto& l : r.slice->problems) std::fprintf(stderr, "prusa-slicer: %s\n", l.c_str());
  }
  std::printf(
      "fold every piece to 90 degrees; keep what folds easily and springs back least: "
      "popup90 profile save NAME --T .. --g_f ..\n");
  return 0;
}

int profile_save(const ProfileArgs& a) {
  Profile p{a.name, {}};
  if (a.T) p.values["T"] = *a.T;
  if (a.T_f) p.values["T_f"] = *a.T_f;
  if (a.g) p.values["g"] = *a.g;
  if (a.g_f) p.values["g_f"] = *a.g_f;
  if (a.nozzle) p.values["nozzle"] = *a.nozzle;
  const std::string path = profiles_path();
  const Profile stored = save_profile(p, path);
  std::printf("saved profile %s in %s: %s\n", stored.name.c_str(), path.c_str(), stored.summary().c_str());
  return 0;
}

int profile_list() {
  const std::string path = profiles_path();
  const auto all = load_profiles(path);
  if (all.empty())
    std::fprintf(stderr, "no profiles in %s yet (popup90 profile save NAME --T .. --g_f ..)\n", path.c_str());
  for (const auto& p : all) std::printf("%s: %s\n", p.name.c_str(), p.summary().c_str());
  return 0;
}

int profile_delete(const std::string& name) {
  const std::string path = profiles_path();
  delete_profile(name, path);
  std::printf("deleted profile %s from %s\n", name.c_str(), path.c_str());
  return 0;
}

}  // namespace popup90::cli
