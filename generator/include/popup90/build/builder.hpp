// Paper §5: slabs, bevels, hinge webs, outline trimming, cut-outs, spatial segmentation and
// relief, as one CSG program. Decisions OpenSCAD cannot take (fallbacks, islands, hole fills)
// are taken here by asking a geometry oracle (csg/geometry.hpp) about sub-trees, and written as
// comments.
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "popup90/csg/csg.hpp"
#include "popup90/csg/geometry.hpp"
#include "popup90/geom/mesh.hpp"

namespace popup90 {

// What the builder found out while it built, beside the program: for the report and the
// terminal, not part of the pop-up (the program alone is what every engine evaluates).
struct PatchNotes {
  // What the target made of the patch: a rectangle (no target, or a base patch), its trimming,
  // or the rectangle it fell back to, and why.
  enum class Shape { rectangle, trimmed, fallback };
  Shape shape = Shape::rectangle;
  std::string why;
  double relief_volume = 0;                    // mm³ at the design's parameters
  double hinge_concave = 0, hinge_convex = 0;  // mm of x its trimming leaves at its folds
};
struct BuildNotes {
  std::map<PatchRef, PatchNotes> patches;  // every patch of the program
  std::vector<std::string> decisions;      // fallbacks and islands, in the order taken
  struct Stats {
    int patches = 0, trimmed = 0, fallbacks = 0, islands = 0, strips = 0;
    double relief_volume = 0;  // mm³, at the design's print parameters
  } stats;
  const PatchNotes& of(PatchRef r) const { return patches.at(r); }
};

struct Built {
  csg::Program program;
  BuildNotes notes;
};

// One PatchSolid per patch (base wall and floor first, then V and H of each component in
// design order). `target`: the placed target mesh, or null for a planar pop-up; with a target,
// `geometry` answers the decisions (the native engine: its cache then holds most of the print).
// The design is assumed to pass check_constraints().
Built build_program(const Design& d, const Kinematics& k, const Mesh* target = nullptr,
                    csg::Geometry* geometry = nullptr, const std::function<void(const std::string&)>& progress = {});

}  // namespace popup90
