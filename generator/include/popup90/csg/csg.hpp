// The CSG description of a pop-up: one tree per patch, in the flat frame (slabs in z ∈ [−T, 0]),
// whose lengths are affine expressions of the print parameters. It knows no OpenSCAD syntax: the
// emitter (scad/) prints it, the native engine and the analytic oracle evaluate the same tree.
#pragma once
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "popup90/model/design.hpp"
#include "popup90/model/kinematics.hpp"
#include "popup90/model/param_ranges.hpp"

namespace popup90::csg {

enum Param { T, T_f, g, g_f };
constexpr int kParams = 4;

// c + Σ k_i · param_i
struct Expr {
  double c = 0;
  std::array<double, kParams> k{};

  Expr() = default;
  Expr(double v) : c(v) {}  // NOLINT: numbers are expressions
  static Expr of(Param p, double coef = 1.0) {
    Expr e;
    e.k[p] = coef;
    return e;
  }
  Expr operator+(const Expr& o) const;
  Expr operator-(const Expr& o) const;
  Expr operator*(double s) const;
  double eval(const PrintParams& p) const;
};

// Axis-aligned rectangle in the flat frame (x, y'); cuts go through the whole slab thickness.
struct Cut {
  Expr x0, x1, y0, y1;
  std::string why;  // comment in the generated file
};

// A patch slab: thickness T below z = 0 over x ∈ [x0, x1], from its concave end y_concave to its
// far end y_far. The top T_f layer (the hinge web) spans the whole length, extended by `lip`
// beyond each end so hinge unions overlap; the full-thickness body stops hinge_concave short of
// the concave end and hinge_far short of the far end, and has a 45° bevel at the far end when
// `bevel` (convex folds).
struct Slab {
  double x0 = 0, x1 = 0, y_concave = 0, y_far = 0;
  Expr hinge_concave, hinge_far;
  bool bevel = false;
  std::array<double, 2> lip{0, 0};
};

// Axis-aligned box (90° frame or flat frame, by context).
struct Box {
  Expr x0, x1, y0, y1, z0, z1;
};

// A node of the CSG tree. Lengths are expressions; `comment` says what the node is, for people
// (an emitter may write it beside the node; no cache or engine reads it).
struct Node;
using NodeP = std::shared_ptr<const Node>;
struct Node {
  enum class Op {
    unite,
    intersect,
    subtract,     // children; subtract: first minus the others
    slab,         // Slab in the flat frame
    cut,          // Cut in the flat frame (through the slab)
    box,          // Box
    target,       // the target mesh, placed in the 90° frame
    to_folded,    // child (flat frame) posed at 90°: p90_pose(kind, pivot, 90)
    to_flat,      // child (90° frame) laid flat: inverse of to_folded
    call,         // the named module `name`
    outline_cut,  // projection of the children (flat) offset by g, within band, through the slab
  };
  Op op{};
  std::vector<NodeP> kids;
  Slab slab;
  Cut cut;
  Box box;
  PatchKind kind = PatchKind::vertical;
  Vec3 pivot{0, 0, 0};
  std::string name;  // call
  double top = 1;    // cut / outline_cut: upper z of the cut in the flat frame
  // outline_cut: holes of the outline that are filled (so no ancestor material is left floating
  // inside a ring-shaped component), decided by the generator.
  std::vector<std::vector<std::array<double, 2>>> fill;
  std::string comment;
};

NodeP unite(std::vector<NodeP> kids, std::string comment = {});
NodeP intersect(std::vector<NodeP> kids, std::string comment = {});
NodeP subtract(std::vector<NodeP> kids, std::string comment = {});
NodeP slab_node(const Slab& s);
NodeP cut_node(const Cut& c, double top = 1);
NodeP box_node(const Box& b, std::string comment = {});
NodeP target_node();
NodeP to_folded(PatchKind kind, const Vec3& pivot, NodeP child);
NodeP to_flat(PatchKind kind, const Vec3& pivot, NodeP child);
NodeP call(const std::string& module);
NodeP outline_cut(const Cut& band, std::vector<NodeP> solids, double top, std::string comment,
                  std::vector<std::vector<std::array<double, 2>>> fill = {});

// A named module of the generated file.
struct Module {
  std::string name;
  std::string doc;
  NodeP body;
};

// One patch: its body in the flat frame, placed at θ by the rigid pose of its PatchRef.
struct PatchSolid {
  PatchRef ref;
  std::string module;  // "patch_3_vertical", "base_wall"
  std::string doc;     // what it is, for the generated comment
  Vec3 pivot;          // concave fold origin at 90° (pose centre)
  Slab slab;           // its rectangle slab (flat frame)
  NodeP body;          // the whole patch solid (flat frame)
};

struct Program {
  std::string name;
  PrintParams defaults;
  ParamRanges ranges;  // the values it holds for, each parameter alone (the builder's decisions)
  Rect card;
  std::string target_file;      // "" for planar designs; else the cleaned target beside the .scad
  std::vector<Module> modules;  // helpers the patches call, in dependency order
  std::vector<PatchSolid> patches;
};

constexpr double kLip = 0.01;  // overlap of hinge webs into their neighbours (mm)

// The reference definition of a slab: its profile polygon in its (s, t) frame (s from the concave
// end, t depth below the top). The native engine extrudes it; scad_lib's p90_slab builds the same
// polygon; slab_depth and the analytic oracle read it.
std::vector<std::array<double, 2>> slab_profile(const Slab& s, const PrintParams& p);
// The depth of the profile at s (0 outside it): the slab's thickness there.
double slab_depth(const Slab& s, const PrintParams& p, double at);

// A body made of a slab and rectangle cuts only (slab − cuts), as planar patches are.
struct PlanarBody {
  Slab slab;
  std::vector<Cut> cuts;
};
// The slab and cuts of such a body, read from its tree; nullopt for any other body.
std::optional<PlanarBody> planar_body(const NodeP& body);

// Analytic oracle (tests): the volume of a program whose bodies are all planar, integrated exactly
// from their slab profiles over the patch rectangles minus the union of cuts; independent of any
// mesh boolean. Throws naming a patch that is not planar.
double analytic_volume(const Program& prog, const PrintParams& p);
// Thickness of the material of a planar body at flat position (x, y), 0 outside or in a cut.
double analytic_thickness(const PlanarBody& b, const PrintParams& p, double x, double y);

}  // namespace popup90::csg
