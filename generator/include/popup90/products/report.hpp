// The fabrication report (NAME.report.md and NAME.report.json beside the STL): what the generator
// made of each patch, the paper's Table 1 figures, how much of the target the pop-up covers, the
// print's overhangs, the fold check and, when sliced, the slicer's estimates.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "popup90/build/builder.hpp"
#include "popup90/csg/csg.hpp"
#include "popup90/geom/coverage.hpp"
#include "popup90/geom/mesh.hpp"
#include "popup90/model/design.hpp"
#include "popup90/model/kinematics.hpp"
#include "popup90/model/target_mesh.hpp"
#include "popup90/verify/fold_check.hpp"
#include "popup90/verify/printability.hpp"

namespace popup90 {

struct PatchReport {
  std::string name;  // "the vertical patch of component 3"
  int component = 0;
  std::string kind;                            // vertical | horizontal
  std::string shape;                           // rectangle (no target) | trimmed | fallback
  std::string why;                             // why it fell back
  double relief_volume = 0;                    // mm³
  double hinge_concave = 0, hinge_convex = 0;  // mm of hinge web along x
};

struct SliceEstimate {
  std::string slicer;  // "PrusaSlicer 2.5.0"
  std::string gcode;   // path
  std::string time;    // as the slicer prints it, e.g. "1h 2m 3s"
  double filament_mm = 0, filament_g = 0;
};

struct FabricationReport {
  std::string design, engine, stl;
  size_t components = 0, triangles = 0;
  double T = 0, T_f = 0, g = 0, g_f = 0, nozzle = 0;
  Box3 print_bbox;
  double print_volume = 0;  // mm³
  // Paper Table 1: height of the target (within the base box) vs height of the flat print.
  double target_height = 0, print_height = 0;
  // Coverage (paper §7): target volume inside the base box, the part of it the folded pop-up
  // fills, and what lies outside the base box (ignored by construction).
  bool has_target = false;
  double target_volume = 0, target_in_base = 0, covered = 0, target_outside_base = 0;
  SurfaceCoverage surface;                  // SPEC §7: the target's surface within 1 mm of the folded pop-up
  std::vector<std::string> target_repairs;  // what was repaired in the target mesh (model/target_mesh)
  std::string target_repair;                // the repair of an open or crossing mesh ("": none)
  double target_repair_distance = 0;        // mm the repair moved the surface (sampled)
  double overhang_area = 0;                 // mm², downward faces steeper than 45° off the bed
  std::vector<PatchReport> patches;
  std::vector<std::string> notes;
  std::optional<FoldCheck> fold;
  std::optional<Printability> printability;
  std::optional<SliceEstimate> slice;

  double coverage() const { return target_in_base > 0 ? covered / target_in_base : 0; }
  // Table 1's ratio: the flat print's height over the target's (the authors' bunny: 0.283).
  double height_ratio() const { return target_height > 0 ? print_height / target_height : 0; }
};

// What a report is made of: the design, its fold geometry, the program the generator built, the
// placed target (if any) and every patch body posed at 90° (for the coverages).
struct ReportInputs {
  const Design& design;
  const Kinematics& kin;
  const csg::Program& program;
  const BuildNotes& notes;
  const Mesh* target = nullptr;
  const TargetInfo* target_info = nullptr;
  std::vector<Mesh> bodies90;
};
// `print`: the stored print mesh (bed at z = 0). Coverage is measured on the patch bodies posed at
// 90° against the target: its volume by vertical rays on a 1 mm grid, its surface by 50,000
// samples (geom/coverage.hpp).
FabricationReport make_report(const ReportInputs& in, const Mesh& print, const std::string& engine,
                              const std::string& stl);
std::string to_markdown(const FabricationReport& r);
std::string to_json(const FabricationReport& r);

}  // namespace popup90
