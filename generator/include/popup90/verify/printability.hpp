// Printability of the flat print, measured on the mesh as stored: every hinge web is T_f thick,
// at least a nozzle long and joins body on both sides (no flap), no material strip between
// cut-outs is thinner than the nozzle, the print fits the bed and is one closed manifold.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "popup90/geom/mesh.hpp"
#include "popup90/model/kinematics.hpp"

namespace popup90 {

struct HingeMeasure {
  std::string name;      // "the concave fold of the vertical patch of component 3"
  double y = 0;          // flat y' of the gap centre where it was measured
  double length = 0;     // mm of web along x (all pieces)
  double shortest = 0;   // shortest piece, mm
  double thickness = 0;  // measured web thickness (mm), mean over the samples
  int pieces = 0;
  double flap = 0;  // mm of web with no body thicker than it on one side (it would hang)
};

struct Printability {
  std::vector<HingeMeasure> hinges;
  double sliver_area = 0;  // mm² of strips narrower than the nozzle (top view)
  int corner_tips = 0;     // acute corners whose points are thinner than the nozzle (not refused)
  double corner_tip_area = 0;
  std::vector<std::string> problems;  // empty: printable
  bool ok() const { return problems.empty(); }
};

// `print`: the stored print mesh (bed at z = 0).
Printability check_printability(const Kinematics& k, const PrintParams& p, const Mesh& print);

// What keeps a solid from the printer ("": nothing), for every print popup90 writes (a pop-up,
// the calibration plate): not empty, closed and manifold, in `pieces` pieces, on the bed (z min
// = 0) and, given a bed (x, y, z in mm), within its x and y. `what` names it: "the print solid", "the plate".
std::string solid_problem(const std::string& what, const MeshReport& r, size_t pieces = 1,
                          const std::array<double, 3>* bed = nullptr);

}  // namespace popup90
