// The builder's working state, shared by its steps (one file each in src/build/): the program
// being built and, per patch, what the steps found out about it. Internal to build/.
#pragma once
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "popup90/build/builder.hpp"
#include "popup90/csg/csg.hpp"
#include "popup90/csg/geometry.hpp"
#include "popup90/model/design.hpp"
#include "popup90/model/kinematics.hpp"

namespace popup90::build {

using csg::Expr;
using csg::NodeP;
constexpr double kOverhangTol = 0.01;  // overhangs below this (interactive-drag residue) hang over a gap anyway
constexpr double kEps = csg::kLip;     // overlaps that keep unions manifold (corefinement does not fuse touching faces)
constexpr double kBlock = 2 * kEps;    // block margins: different from kEps so no two faces coincide
inline const Expr g = Expr::of(csg::g), g_f = Expr::of(csg::g_f);

// What the steps know of one patch beside its csg::PatchSolid.
struct PatchState {
  bool trimmed = false;                   // its trimming holds (else it keeps its rectangle)
  NodeP slab90, webs, bare;               // what its trimming is made of: bare slab, hinge webs, gaps left
                                          // without web (90° frame; null: none)
  NodeP sweep, relief;                    // calls of its sweep region and relief modules (null: no relief)
  std::optional<std::vector<Ring>> deep;  // where the target leaves a hole in its slab past the
                                          // thickest web (flat), once a child hinged to it asked
  std::vector<csg::Cut> gaps;             // its own gaps: overhangs past its support (slab_patch)
  std::vector<csg::Interval> convex_web;  // where its trimming keeps its convex web (x)
  NodeP hinge_zones;                      // its hinge gaps over its whole width (flat), for its outline
};

struct Build {
  Build(const Design& d, const Kinematics& k, bool has_target, csg::Geometry* geo);
  const Design& d;
  const Kinematics& k;
  const bool has_target;
  csg::Geometry* const geo;  // answers the decisions (with a target)
  const double top;          // upper z of cuts through everything above a slab
  csg::Program prog;
  BuildNotes notes;
  std::map<PatchRef, PatchState> patch;
  std::map<int, std::vector<NodeP>> outline;  // component -> its flat solids for outline cuts
  std::map<int, NodeP> outline_cut;           // component -> its outline cut-out (holes filled)
  std::function<void(const std::string&)> progress;

  bool trimmed(PatchRef r) const;
  csg::PatchSolid* solid(PatchRef r);
  void note(const std::string& s) { notes.decisions.push_back(s); }
  void tell(const std::string& s) const {
    if (progress) progress(s);
  }
};

// Names of the modules a patch may own in the generated file.
std::string short_name(PatchRef r);  // "wall", "3_vertical"
inline std::string trimming_module(PatchRef r) { return "trimmed_" + short_name(r); }
inline std::string sweep_module(PatchRef r) { return "sweep_" + short_name(r); }
inline std::string relief_module(PatchRef r) { return "relief_" + short_name(r); }

// The steps, in the order build_program takes them.
csg::PatchSolid slab_patch(Build& b, PatchRef r);             // slabs.cpp: slab, doc, overhang gaps
void trim(Build& b, csg::PatchSolid& v, csg::PatchSolid& h);  // trim.cpp: outline trimming of a component
void segment(Build& b);                                       // relief.cpp: spatial segmentation, relief
void merge_sweeps(Build& b);                                  // trim.cpp: trimming ∪ relief met once
void fall_back_split(Build& b);                               // islands.cpp: trimmed patches split by cut-outs
void assemble(Build& b, csg::PatchSolid& s, bool final);      // cutouts.cpp: body = slab − cuts − cut-outs
void remove_islands(Build& b, csg::PatchSolid& s);            // islands.cpp: pieces off the concave hinge
void remove_strips(Build& b);                                 // strips.cpp: what no nozzle traces

// The cuts that free the concave end of patch r over x [x0, x1] where nothing is hinged to it: a
// gap g through the slab, and past the end of its hinge web (g_f long) when g_f > g.
std::vector<csg::Cut> concave_end_gaps(PatchRef r, const ComponentGeometry& cg, double x0, double x1);

// The depth just past the thickest web the ranges offer (mm below a patch's top face).
double below_webs(const ParamRanges& r);
// Where the target does not fill patch s's slab region at every depth from d0 to d1 below its
// top face (flat shadow): the same at every T, T_f and g_f, unlike the slab's own shape.
std::vector<Ring> unfilled(Build& b, const csg::PatchSolid& s, double d0, double d1);

// Whether a piece (flat bounding box) of patch r reaches its concave end, or its convex end.
bool reaches(const Kinematics& k, PatchRef r, const Box3& b, bool concave_end);

}  // namespace popup90::build
