// The fold check: every patch body placed rigidly at θ from 180° (flat) to 90° (popped up), and
// the clearance between bodies measured at each step. Patches joined by a hinge are compared
// outside the hinge zone (where the thin web bends and the bodies meet by design).
#pragma once
#include <string>
#include <vector>

#include "popup90/geom/mesh.hpp"
#include "popup90/model/kinematics.hpp"

namespace popup90 {

struct PatchBody {
  PatchRef ref;
  Mesh flat;  // the patch solid in the CSG's flat frame (bed at z = −T)
};

struct FoldCheckOptions {
  int steps = 91;         // θ = 180, ..., 90 evenly (≥ 91: one per degree)
  double near = 2.0;      // mm: pairs farther apart than this are not measured
  double contact = 1e-3;  // mm: closer than this (outside hinge zones) counts as interference
  double hinge_zone = 0;  // mm from a hinge axis where a joined pair is not compared (0: 2 T + g_f)
};

struct FoldContact {
  std::string a, b;       // patch names
  bool joined = false;    // hinged to each other
  double theta = 180;     // degrees
  double clearance = 0;   // mm (0 when they cross)
  bool crossing = false;  // surfaces cross
  Vec3 where{0, 0, 0};    // where (at θ; 180°: the flat frame): the closest point or a crossing
};

struct FoldCheck {
  int poses = 0;                           // θ values evaluated (steps plus bisections)
  bool measured = false;                   // some pair came within `near`
  FoldContact closest;                     // the smallest clearance seen (if measured)
  std::vector<FoldContact> interferences;  // first θ of each interfering pair
  bool ok() const { return interferences.empty(); }
};

FoldCheck check_fold(const Kinematics& k, const PrintParams& p, const std::vector<PatchBody>& bodies,
                     const FoldCheckOptions& o = {});

}  // namespace popup90
