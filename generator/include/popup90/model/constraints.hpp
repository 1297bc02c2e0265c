// The constraints of paper §3.3 / SPEC §3, checked on the design before any geometry.
#pragma once
#include <string>
#include <vector>

#include "popup90/model/design.hpp"
#include "popup90/model/kinematics.hpp"

namespace popup90 {

enum class Rule { connectivity, no_overlap, maximum_size, minimum_height, minimum_width, fold_length, sliver };
const char* to_string(Rule r);

struct Violation {
  int component = 0;  // 0: the base / the whole design
  Rule rule{};
  std::string message;      // the numbers involved, e.g. "height 1.5 < T = 2.0"
  std::string str() const;  // "component 7: minimum height: height 1.5 < T = 2.0"
};

// A material piece of a concave fold line: x interval after the cut-outs of the children that
// straddle it (each widened by g) and limited to the patch it is hinged to.
struct HingePiece {
  double x0, x1;
};
// Hinge pieces of fold `which` (vertical / horizontal; base fold for id 0) of component `id`.
std::vector<HingePiece> hinge_pieces(const Kinematics& k, const PrintParams& p, int id, PatchKind which);

// A hinge gap of the flat print, which a T_f web spans: the base fold, each component's two concave
// folds (on the child side) and both sides of its convex fold.
struct HingeGap {
  std::string name;                // "the concave fold of the vertical patch of component 3"
  std::vector<HingePiece> pieces;  // where the fold is a hinge (between the cut-outs of the children on it)
  double y = 0;                    // flat y' of the gap's centre line
  // Flat y' just past the web on each side of the fold, where the body must be deeper than the
  // web (past a convex fold's 45° bevels, which are thinner than the web nearer the fold).
  double body_lo = 0, body_hi = 0;
};
std::vector<HingeGap> hinge_gaps(const Kinematics& k, const PrintParams& p);

std::vector<Violation> check_constraints(const Design& d, const Kinematics& k);

// The violations as lines "FILE: component 7: minimum height: ...", at most `max` of them and then
// one line counting the rest by rule: a design of 1000 overlapping components prints 51 lines,
// not half a million.
std::vector<std::string> violation_lines(const std::string& file, const std::vector<Violation>& v, size_t max = 50);

}  // namespace popup90
