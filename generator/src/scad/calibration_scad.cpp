#include "popup90/scad/calibration_scad.hpp"

#include <kainjow/mustache.hpp>

#include "popup90/base/error.hpp"
#include "popup90/scad/scad_emitter.hpp"
#include "resources.hpp"

namespace popup90 {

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

}  // namespace popup90
