// popup90 calibrate and popup90 profile: tune T, T_f, g, g_f for a printer and filament (paper
// §3.2: "these should be tuned depending on the printer device and materials").
#include <cstdio>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "options.hpp"
#include "popup90/base/error.hpp"
#include "popup90/model/profiles.hpp"
#include "popup90/pipeline/calibrate.hpp"
#include "popup90/pipeline/pipeline.hpp"
#include "terminal.hpp"

namespace popup90::cli {

namespace {

struct CalibrateArgs {
  std::string out, T = "1:0.5:3", g_f = "0.1:0.2:0.7", profile, openscad, bed;
  std::optional<double> T_f, g, piece_T, piece_g_f;  // unset: the profile's, else popup90's defaults
  double width = 24, length = 14, label = 0.4, timeout = kDefaultToolTimeout;
  bool force = false, preview = false, slice = false, quiet = false;
};

struct ProfileArgs {
  std::string name;
  std::optional<double> T, T_f, g, g_f, nozzle;
};

}  // namespace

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
  TerminalProgress progress(a.quiet);
  o.progress = &progress;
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

void add_tune_commands(CLI::App& app, Command& chosen) {
  // Tuning for a printer and filament (paper §3.2): calibrate, profile save/list/delete.
  const auto ca = std::make_shared<CalibrateArgs>();
  auto* cal = app.add_subcommand(
      "calibrate", "write and render the hinge test plate: one piece per (T, g_f) pair, a convex fold, a g gap");
  cal->add_option("-o,--output", ca->out, "output folder (calibrate.scad, calibrate.stl, calibrate.json)")->required();
  cal->add_option("--T", ca->T, "patch thicknesses, one row each: FROM:STEP:TO or one value (default 1:0.5:3)");
  cal->add_option("--g_f", ca->g_f, "hinge gaps, one column each: FROM:STEP:TO or one value (default 0.1:0.2:0.7)");
  cal->add_option("--T_f", ca->T_f, "hinge web thickness of every piece (default: the profile's, else 0.2)")
      ->check(positive());
  cal->add_option("--g", ca->g, "gap around the flap of the g-gap piece (default: the profile's, else 0.5)")
      ->check(positive());
  cal->add_option("--piece-T", ca->piece_T, "T of the convex and g-gap pieces (default: the profile's, else 2)")
      ->check(positive());
  cal->add_option("--piece-g_f", ca->piece_g_f, "g_f of the convex and g-gap pieces (default: the profile's, else 0.5)")
      ->check(positive());
  cal->add_option("--profile", ca->profile, "take T_f, g and the convex/g-gap pieces' T, g_f from a saved profile");
  cal->add_option("--width", ca->width, "width of every piece along its fold, mm (default 24)")->check(positive());
  cal->add_option("--length", ca->length, "length of each patch across the fold, mm (default 14)")->check(positive());
  cal->add_option("--label", ca->label, "height of the embossed labels, mm; 0: none (default 0.4)")
      ->check(non_negative());
  cal->add_option("--bed", ca->bed, "bed size X,Y in mm the plate must fit (default 220,220)");
  cal->add_option("--openscad", ca->openscad, "openscad executable (default: from PATH)");
  cal->add_flag("--preview", ca->preview, "also calibrate.png");
  cal->add_flag("--slice", ca->slice, "also calibrate.gcode, sliced by prusa-slicer (print time and filament)");
  cal->add_flag("--force", ca->force, "overwrite a calibrate.scad you edited");
  cal->add_flag("-q,--quiet", ca->quiet, "no progress output");
  cal->add_option("--timeout", ca->timeout,
                  "seconds openscad or prusa-slicer may run before popup90 stops it; 0: no limit")
      ->default_val(kDefaultToolTimeout)
      ->check(non_negative());
  on_run(cal, chosen, [ca] { return calibrate(*ca); });

  auto* prof =
      app.add_subcommand("profile", "keep named print-parameter sets (in $XDG_CONFIG_HOME/popup90/profiles.json)");
  prof->require_subcommand(1);
  const auto pa = std::make_shared<ProfileArgs>();
  auto* psave = prof->add_subcommand("save", "save a profile, or update the values it names");
  psave->add_option("name", pa->name, "e.g. eTPU-95A@0.4mm")->required();
  psave->add_option("--T", pa->T, "patch thickness, mm")->check(positive());
  psave->add_option("--T_f", pa->T_f, "hinge web thickness, mm")->check(positive());
  psave->add_option("--g", pa->g, "gap between patches that are not hinged, mm")->check(positive());
  psave->add_option("--g_f", pa->g_f, "hinge gap, mm")->check(positive());
  psave->add_option("--nozzle", pa->nozzle, "nozzle diameter, mm")->check(positive());
  on_run(psave, chosen, [pa] { return profile_save(*pa); });
  auto* plist = prof->add_subcommand("list", "print the saved profiles");
  on_run(plist, chosen, [] { return profile_list(); });
  auto* pdel = prof->add_subcommand("delete", "delete a profile");
  pdel->add_option("name", pa->name, "the profile")->required();
  on_run(pdel, chosen, [pa] { return profile_delete(pa->name); });
}

}  // namespace popup90::cli
