#include "popup90/pipeline/calibrate.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"
#include "popup90/base/output_set.hpp"
#include "popup90/scad/calibration_scad.hpp"
#include "popup90/scad/openscad_runner.hpp"
#include "popup90/scad/previews.hpp"
#include "popup90/scad/scad_emitter.hpp"

namespace popup90 {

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
  Progress& progress = or_silent(o.progress);
  r.scad = out.final_path("calibrate.scad");
  r.stl = out.final_path("calibrate.stl");
  r.openscad_version = os.label();
  try {
    write_file_atomic(out.staged("popup90.scad"), scad_library_file());
    const std::string scad = out.staged("calibrate.scad"), stl = out.staged("calibrate.stl");
    write_file_atomic(scad, emit_calibration_scad(p));
    progress.say("rendering " + r.scad + " (" + std::to_string(p.pieces()) + " pieces) with " + r.openscad_version);
    const Mesh mesh =
        as_stored(render_to_mesh(os, scad, {}, out.scratch("calibrate.openscad.stl"), &progress, &r.seconds));
    r.report = analyze(mesh);
    // The same checks as every pop-up's print (verify/printability.hpp), for its pieces and bed.
    if (const std::string why = solid_problem("the plate", r.report, p.pieces(), &f.bed); !why.empty())
      throw Error(r.stl + ": " + why + "; not written");
    write_stl_binary(stl, mesh);
    if (o.slice) {
      progress.say("slicing with prusa-slicer");
      r.slice = slice_with_prusa(stl, out.staged("calibrate.gcode"), o.timeout);
      r.slice->estimate.gcode = out.final_path("calibrate.gcode");
    }
    if (o.preview) {
      r.png = out.final_path("calibrate.png");
      progress.say("preview " + r.png);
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
