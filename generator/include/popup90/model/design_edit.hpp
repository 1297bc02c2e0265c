// The design loop of paper §4 for the command line: propose a base for a target, place a
// component on a concave fold with the paper's default proportions, resize, move, delete a
// subtree, and the tree as text. Edits change a Design in memory; the CLI checks the
// constraints and writes the file (design_to_json keeps it in one stable layout).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "popup90/geom/mesh.hpp"
#include "popup90/model/design.hpp"
#include "popup90/model/kinematics.hpp"

namespace popup90 {

// A concave fold a component can be placed on: the base fold, or fold `vertical` (the foot of
// V(C)) / `horizontal` (the back of H(C)) of component C. Written "base", "3.vertical", "3.horizontal".
struct FoldRef {
  int component = 0;
  FoldKind kind = FoldKind::base;
};
FoldRef parse_fold_ref(const Design& d, const std::string& text);  // throws Error naming what is wrong
std::string to_string(FoldRef f);

// An interval along a fold, measured from the fold's left end (as Component::x).
struct Span {
  double x0 = 0, x1 = 0;
  double length() const { return x1 - x0; }
};
// The free part of a fold: its length minus its children, each widened by g on both sides.
std::vector<Span> free_spans(const Design& d, const Kinematics& k, FoldRef f);

// The paper's defaults for a new component: width 0.8 of the free span, height and depth 0.35 of
// the fold's free wall and floor (rounded down to 0.1 mm).
constexpr double kDefaultWidthShare = 0.8, kDefaultHeightShare = 0.35;

struct Placement {
  std::optional<double> at;  // X of the centre, on a free span (default: the middle of the longest span)
  std::optional<double> width, height, depth;
};
// Adds a component on fold f centred on the chosen free span (or at `at`); returns its id
// (one more than the largest). Throws Error when the fold has no free span.
int add_component(Design& d, FoldRef f, const Placement& p);

// New sizes for a component. Width changes about its centre; its children keep their place.
struct Resize {
  std::optional<double> width, height, depth;
};
void resize_component(Design& d, int id, const Resize& r);
// Moves a component (and everything on it) along its fold by dx.
void move_component(Design& d, int id, double dx);
// Removes a component and all its descendants; returns their ids, the component first.
std::vector<int> delete_component(Design& d, int id);

// The tree with sizes, positions and the free spans of every fold (popup90 list).
std::string tree_text(const Design& d);

// A base for a target whose placed bounding box (scale and up applied, not translated) is
// `box`. Patches can only be trimmed to the target where their concave folds lie inside it, so
// the base fold runs through the target: centred in X, `behind` of its depth behind the wall
// (the paper's bunny: 0.4; what is behind the wall is lost, paper §7) and its bottom kSink mm
// below the floor (as the shipped bunny); `margin` of room around it. Sets d.base and
// d.target->translate.
constexpr double kSink = 1.0;
void fit_base_to_target(Design& d, const Box3& box, double margin, double behind);

}  // namespace popup90
