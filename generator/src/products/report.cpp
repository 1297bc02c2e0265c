#include "popup90/products/report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "popup90/model/constraints.hpp"

namespace popup90 {

namespace {

const char* shape_name(PatchNotes::Shape s) {
  switch (s) {
    case PatchNotes::Shape::trimmed:
      return "trimmed";
    case PatchNotes::Shape::fallback:
      return "fallback";
    default:
      return "rectangle";
  }
}

std::string num(double v, int digits = 1) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// Projected area of downward faces steeper than 45° that do not rest on the bed: where a slicer
// would put support.
double overhang_area(const Mesh& m) {
  double a = 0;
  for (const auto& t : m.triangles) {
    const Vec3 &p = m.vertices[t[0]], &q = m.vertices[t[1]], &r = m.vertices[t[2]];
    const Vec3 n = glm::cross(q - p, r - p);
    const double len = glm::length(n);
    if (len == 0 || n.z / len > -std::sqrt(0.5) - 1e-6) continue;  // the 45° bevels print without support
    if (std::min({p.z, q.z, r.z}) < 0.01) continue;                // on the bed
    a += -n.z / 2;
  }
  return a;
}

}  // namespace

FabricationReport make_report(const ReportInputs& in, const Mesh& print, const std::string& engine,
                              const std::string& stl) {
  FabricationReport r;
  const Design& d = in.design;
  r.design = d.name;
  r.engine = engine;
  r.stl = stl;
  r.components = d.components.size();
  r.T = d.print.T, r.T_f = d.print.T_f, r.g = d.print.g, r.g_f = d.print.g_f, r.nozzle = d.print.nozzle;
  const MeshReport mr = analyze(print);
  r.triangles = mr.triangles;
  r.print_bbox = mr.bbox;
  r.print_volume = mr.volume;
  r.print_height = mr.bbox.max.z - mr.bbox.min.z;
  r.overhang_area = overhang_area(print);
  r.notes = in.notes.decisions;
  for (const auto& s : in.program.patches) {
    PatchReport pr;
    pr.name = patch_name(s.ref);
    pr.component = s.ref.component;
    pr.kind = to_string(s.ref.kind);
    const PatchNotes& n = in.notes.of(s.ref);
    pr.shape = shape_name(n.shape);
    pr.why = n.why;
    pr.relief_volume = n.relief_volume;
    if (n.shape == PatchNotes::Shape::trimmed) {
      pr.hinge_concave = n.hinge_concave, pr.hinge_convex = n.hinge_convex;
    } else {
      for (const auto& h : hinge_pieces(in.kin, d.print, s.ref.component, s.ref.kind)) pr.hinge_concave += h.x1 - h.x0;
      const ComponentGeometry& cg = in.kin.component(s.ref.component);
      pr.hinge_convex = s.ref.component == 0 ? 0 : cg.x1 - cg.x0;
    }
    r.patches.push_back(pr);
  }
  if (in.target && in.target_info) {
    r.has_target = true;
    r.target_volume = in.target_info->volume;
    r.target_repairs = in.target_info->repairs;
    r.target_repair = in.target_info->repair;
    r.target_repair_distance = in.target_info->repair_distance;
    const Box3 base{{0, -d.base.depth, 0}, {d.base.width, 0, d.base.height}};
    r.target_height = height_in_base(in.target_info->bbox, d.base);
    std::vector<const Mesh*> parts;
    for (const auto& m : in.bodies90) parts.push_back(&m);
    const OverlapVolumes ov = overlap_volumes(parts, *in.target, base, 1.0);
    r.target_in_base = ov.b;
    r.covered = ov.both;
    r.target_outside_base = std::max(0.0, r.target_volume - ov.b);
    r.surface = surface_coverage(*in.target, parts, base);
  }
  return r;
}

std::string to_json(const FabricationReport& r) {
  nlohmann::ordered_json j;
  j["format"] = "popup90-report/1";
  j["design"] = r.design;
  j["engine"] = r.engine;
  j["stl"] = r.stl;
  j["components"] = r.components;
  j["print"] = {{"T", r.T}, {"T_f", r.T_f}, {"g", r.g}, {"g_f", r.g_f}, {"nozzle", r.nozzle}};
  j["flat_print"] = {{"triangles", r.triangles},
                     {"volume_mm3", r.print_volume},
                     {"bbox_mm",
                      {{r.print_bbox.min.x, r.print_bbox.min.y, r.print_bbox.min.z},
                       {r.print_bbox.max.x, r.print_bbox.max.y, r.print_bbox.max.z}}},
                     {"height_mm", r.print_height},
                     {"overhang_area_mm2", r.overhang_area}};
  if (r.has_target) {
    j["table1"] = {
        {"target_height_mm", r.target_height}, {"print_height_mm", r.print_height}, {"ratio", r.height_ratio()}};
    j["coverage"] = {{"target_volume_mm3", r.target_volume},
                     {"target_in_base_mm3", r.target_in_base},
                     {"covered_mm3", r.covered},
                     {"coverage", r.coverage()},
                     {"ignored_in_base_mm3", r.target_in_base - r.covered},
                     {"target_outside_base_mm3", r.target_outside_base},
                     {"surface",
                      {{"front", r.surface.front_ratio()},
                       {"all", r.surface.all_ratio()},
                       {"within_mm", r.surface.within},
                       {"samples", r.surface.samples},
                       {"in_base", r.surface.in_base},
                       {"front_visible", r.surface.front}}}};
    j["target_repair"] = {
        {"repair", r.target_repair}, {"surface_moved_mm", r.target_repair_distance}, {"all", r.target_repairs}};
  }
  for (const auto& p : r.patches)
    j["patches"].push_back({{"name", p.name},
                            {"component", p.component},
                            {"kind", p.kind},
                            {"shape", p.shape},
                            {"why", p.why},
                            {"relief_volume_mm3", p.relief_volume},
                            {"hinge_concave_mm", p.hinge_concave},
                            {"hinge_convex_mm", p.hinge_convex}});
  j["notes"] = r.notes;
  if (r.fold) {
    j["fold_check"] = {{"ok", r.fold->ok()}, {"poses", r.fold->poses}};
    if (r.fold->measured)
      j["fold_check"]["closest"] = {{"a", r.fold->closest.a},
                                    {"b", r.fold->closest.b},
                                    {"theta_deg", r.fold->closest.theta},
                                    {"clearance_mm", r.fold->closest.clearance}};
    for (const auto& c : r.fold->interferences)
      j["fold_check"]["interferences"].push_back(
          {{"a", c.a}, {"b", c.b}, {"theta_deg", c.theta}, {"crossing", c.crossing}});
  }
  if (r.printability) {
    auto& pj = j["printability"];
    pj["ok"] = r.printability->ok();
    pj["sliver_area_mm2"] = r.printability->sliver_area;
    pj["acute_corner_tips"] = r.printability->corner_tips;
    pj["acute_corner_tip_area_mm2"] = r.printability->corner_tip_area;
    pj["problems"] = r.printability->problems;
    for (const auto& h : r.printability->hinges)
      pj["hinges"].push_back({{"name", h.name},
                              {"y_mm", h.y},
                              {"length_mm", h.length},
                              {"shortest_mm", h.shortest},
                              {"thickness_mm", h.thickness},
                              {"pieces", h.pieces}});
  }
  if (r.slice)
    j["slicer"] = {{"slicer", r.slice->slicer},
                   {"gcode", r.slice->gcode},
                   {"time", r.slice->time},
                   {"filament_mm", r.slice->filament_mm},
                   {"filament_g", r.slice->filament_g}};
  return j.dump(2) + "\n";
}

std::string to_markdown(const FabricationReport& r) {
  std::ostringstream o;
  o << "# " << r.design << ": fabrication report\n\n"
    << "Print `" << r.stl << "` (" << r.engine << "): " << r.triangles << " triangles, " << num(r.print_volume)
    << " mm³, " << num(r.print_bbox.max.x - r.print_bbox.min.x) << " × " << num(r.print_bbox.max.y - r.print_bbox.min.y)
    << " × " << num(r.print_height, 2) << " mm. Parameters: T " << num(r.T, 2) << ", T_f " << num(r.T_f, 2) << ", g "
    << num(r.g, 2) << ", g_f " << num(r.g_f, 2) << ", nozzle " << num(r.nozzle, 2) << " mm.\n\n";
  if (r.has_target) {
    o << "| Table 1 | |\n|---|---|\n"
      << "| height of the target (in the base box) | " << num(r.target_height, 2) << " mm |\n"
      << "| height of the flat print | " << num(r.print_height, 2) << " mm |\n"
      << "| ratio | " << num(r.height_ratio(), 3) << " |\n\n";
    o << "Surface coverage: " << num(100 * r.surface.front_ratio(), 1)
      << " % of the target's front-visible surface inside the base box lies within " << num(r.surface.within, 1)
      << " mm of the folded pop-up (" << num(100 * r.surface.all_ratio(), 1) << " % of all its surface there; "
      << r.surface.samples << " samples).\n\n";
    o << "Target coverage: the folded pop-up fills " << num(100 * r.coverage(), 1)
      << " % of the target inside the base box (" << num(r.covered, 0) << " of " << num(r.target_in_base, 0)
      << " mm³); " << num(r.target_in_base - r.covered, 0) << " mm³ of it is not reproduced, and "
      << num(r.target_outside_base, 0) << " mm³ of the target lies outside the base box (ignored by construction).\n\n";
    if (!r.target_repairs.empty()) {
      o << "Target mesh, as popup90 prepared it (repairs, simplification):\n";
      for (const auto& x : r.target_repairs) o << "- " << x << "\n";
      o << "\n";
    }
  }
  o << "Overhang of the flat print (downward faces steeper than 45° off the bed, a support estimate): "
    << num(r.overhang_area, 1) << " mm².\n\n";
  o << "| patch | shape | relief (mm³) | concave hinge (mm) | convex hinge (mm) |\n|---|---|---|---|---|\n";
  for (const auto& p : r.patches)
    o << "| " << p.name << " | " << p.shape << (p.why.empty() ? "" : ": " + p.why) << " | " << num(p.relief_volume, 0)
      << " | " << num(p.hinge_concave, 2) << " | " << (p.component == 0 ? "-" : num(p.hinge_convex, 2)) << " |\n";
  if (!r.notes.empty()) {
    o << "\nDecisions of the generator:\n\n";
    for (const auto& n : r.notes) o << "- " << n << "\n";
  }
  if (r.fold) {
    o << "\nFold check (" << r.fold->poses << " poses from 180° to 90°): ";
    if (r.fold->ok())
      o << "no collisions";
    else
      o << r.fold->interferences.size() << " interfering pair(s)";
    if (r.fold->measured)
      o << "; closest " << num(r.fold->closest.clearance, 3) << " mm between " << r.fold->closest.a << " and "
        << r.fold->closest.b << " at " << num(r.fold->closest.theta, 1) << "°";
    o << ".\n";
  }
  if (r.printability) {
    const auto& pr = *r.printability;
    double shortest = 1e300, tmin = 1e300, tmax = 0;
    for (const auto& h : pr.hinges)
      if (h.pieces)
        shortest = std::min(shortest, h.shortest), tmin = std::min(tmin, h.thickness),
        tmax = std::max(tmax, h.thickness);
    o << "\nPrintability: " << (pr.ok() ? "ok" : std::to_string(pr.problems.size()) + " problem(s)") << "; "
      << pr.hinges.size() << " hinge gaps measured on the mesh, webs " << num(tmin, 3) << "–" << num(tmax, 3)
      << " mm thick, shortest piece " << num(shortest, 2)
      << " mm; strips narrower than the nozzle: " << num(pr.sliver_area, 2) << " mm²; acute corner tips "
      << pr.corner_tips << " (" << num(pr.corner_tip_area, 2) << " mm²).\n";
    for (const auto& p : pr.problems) o << "- " << p << "\n";
  }
  if (r.slice)
    o << "\nSliced with " << r.slice->slicer << " (`" << r.slice->gcode << "`): print time " << r.slice->time
      << ", filament " << num(r.slice->filament_mm / 1000, 2) << " m (" << num(r.slice->filament_g, 1) << " g).\n";
  else
    o << "\nNot sliced (`popup90 render --slice` runs PrusaSlicer when it is installed).\n";
  return o.str();
}

}  // namespace popup90
