#include "popup90/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <kainjow/mustache.hpp>

#include "popup90/error.hpp"
#include "popup90/files.hpp"
#include "popup90/openscad_runner.hpp"
#include "popup90/output_set.hpp"
#include "popup90/previews.hpp"
#include "popup90/scad_emitter.hpp"
#include "resources.hpp"

namespace popup90 {

namespace fs = std::filesystem;

namespace {
constexpr size_t kMaxValues = 12;  // per sweep: a plate is one print, not a batch
constexpr double kFlapMargin = 4;  // calibrate.scad's flap_margin: the g-gap flap's distance from the sides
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

std::string emit_calibration_scad(const Plate& p) {
  using kainjow::mustache::data;
  kainjow::mustache::mustache tmpl{std::string(resources::kCalibrateTemplate)};
  if (!tmpl.is_valid()) throw Error("internal: invalid calibrate template: " + tmpl.error_message());
  auto sweep = [](const Sweep& s) {
    return fmt_exact(s.from) + ", " + fmt_exact(s.step) + ", " + fmt_exact(s.step > 0 ? s.to : s.from);
  };
  data d;
  d.set("version", std::string(POPUP90_VERSION));
  d.set("hash", std::string("0000000000000000"));
  d.set("T_sweep", sweep(p.T));
  d.set("g_f_sweep", sweep(p.g_f));
  d.set("T_f", fmt_exact(p.fixed.T_f));
  d.set("T", fmt_exact(p.fixed.T));
  d.set("g_f", fmt_exact(p.fixed.g_f));
  d.set("g", fmt_exact(p.fixed.g));
  d.set("piece_width", fmt_exact(p.piece_width));
  d.set("patch_length", fmt_exact(p.patch_length));
  d.set("spacing", fmt_exact(p.spacing));
  d.set("label_height", fmt_exact(p.label_height));
  d.set("flap_margin", fmt_exact(kFlapMargin));
  d.set("bed", fmt_exact(p.fixed.bed[0]) + ", " + fmt_exact(p.fixed.bed[1]));
  return stamp_hash(tmpl.render(d));
}

CalibrateResult calibrate(const Plate& p, const CalibrateOptions& o) {
  check_plate(p);
  // All outputs or none, every refusal before the render (output_set.hpp).
  OutputSet out(o.out_dir, {});
  const bool force = o.force;
  const auto generated = [force](const std::string& path, const std::string& text) {
    check_generated_file(path, text, force);
  };
  out.plan("popup90.scad", generated);
  out.plan("calibrate.scad", generated);
  const PrintParams& f = p.fixed;
  std::vector<Profile> sets{{"plate", print_values(f)}};
  sets.insert(sets.end(), o.profiles.begin(), o.profiles.end());
  const std::string json = out.final_path("calibrate.json");
  out.plan_merged(
      "calibrate.json",
      [=](const std::optional<std::string>& old) {
        return parameter_sets_text(old, json, sets, {"T", "T_f", "g", "g_f"}, force);
      },
      [force](const std::string& path, const std::string& text) { check_parameter_sets_file(path, text, force); });
  out.plan("calibrate.stl");
  if (o.slice) out.plan("calibrate.gcode");
  if (o.preview) out.plan("calibrate.png");
  Openscad os = find_openscad(o.openscad);  // the CLI: the wasm build has no fonts for the labels
  os.timeout = o.timeout;

  CalibrateResult r;
  r.scad = out.final_path("calibrate.scad");
  r.stl = out.final_path("calibrate.stl");
  r.openscad_version = os.label();
  try {
    write_file_atomic(out.staged("popup90.scad"), scad_library_file());
    const std::string scad = out.staged("calibrate.scad"), stl = out.staged("calibrate.stl");
    write_file_atomic(scad, emit_calibration_scad(p));
    if (o.progress)
      std::fprintf(stderr, "popup90: rendering %s (%zu pieces) with %s\n", r.scad.c_str(), p.pieces(),
                   r.openscad_version.c_str());
    const Mesh mesh =
        as_stored(render_to_mesh(os, scad, {}, out.scratch("calibrate.openscad.stl"), o.progress, &r.seconds));
    r.report = analyze(mesh);
    const auto fail = [&](const std::string& why) { throw Error(r.stl + ": " + why + "; not written"); };
    if (!r.report.closed_manifold()) fail("the plate is not closed and manifold: " + r.report.summary());
    if (r.report.components != p.pieces())
      fail("the plate has " + std::to_string(r.report.components) + " pieces, expected " + std::to_string(p.pieces()));
    const Box3& b = r.report.bbox;
    if (std::fabs(b.min.z) > 1e-4) fail("the plate does not sit on the bed (z min = " + fmt_len(b.min.z) + ")");
    if (b.max.x - b.min.x > f.bed[0] + 1e-6 || b.max.y - b.min.y > f.bed[1] + 1e-6)
      fail("the plate does not fit the bed");
    write_stl_binary(stl, mesh);
    if (o.slice) {
      if (o.progress) std::fprintf(stderr, "popup90: slicing with prusa-slicer\n");
      r.slice = slice_with_prusa(stl, out.staged("calibrate.gcode"), o.timeout);
      r.slice->estimate.gcode = out.final_path("calibrate.gcode");
    }
    if (o.preview) {
      r.png = out.final_path("calibrate.png");
      if (o.progress) std::fprintf(stderr, "popup90: preview %s\n", r.png.c_str());
      // Folded part way, so the picture shows what the pieces are for.
      preview_png(scad, out.staged("calibrate.png"), {"-D", "fold=50", "--camera=0,0,0,60,0,30,0"}, o.openscad,
                  o.timeout);
    }
    r.files = out.commit();
  } catch (const Error& e) {
    throw Error(out.unstaged(e.what()));
  }
  return r;
}

}  // namespace popup90
