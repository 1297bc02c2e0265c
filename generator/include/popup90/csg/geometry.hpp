// What the builder asks about the solids of a program while it builds it: its decisions (does a
// trimming keep its hinges? which pieces are islands? which holes to fill? where is a support
// trimmed away?) need geometry, not a particular engine. The native engine answers them
// (native/native_engine.hpp); a test can answer them some other way.
//
// Every question names the program it is about: a node's `call`s are resolved in it, so the
// builder may change a module's body between two questions (answers follow the node's content).
#pragma once
#include <array>
#include <utility>
#include <vector>

#include "popup90/csg/csg.hpp"
#include "popup90/geom/projection.hpp"

namespace popup90::csg {

using Interval = std::pair<double, double>;

class Geometry {
 public:
  virtual ~Geometry() = default;
  // The x ranges the program will meet the target in (one per component), before the first
  // question: an engine may prepare the target for them.
  virtual void plan_target(const std::vector<Interval>& x_ranges) = 0;
  // Bounding boxes of the connected pieces of the solid of `n` (none: empty), in a fixed order.
  virtual std::vector<Box3> pieces(const Program& prog, const NodeP& n) = 0;
  // Volume of the solid of `n` (mm³).
  virtual double volume(const Program& prog, const NodeP& n) = 0;
  // The x intervals (merged, ascending) of the pieces of (solid of `n`) ∩ `box`.
  virtual std::vector<Interval> x_cover(const Program& prog, const NodeP& n, const Box3& box) = 0;
  // Whether the union of the pieces `which` (indices into pieces()) meets `box`.
  virtual bool pieces_meet(const Program& prog, const NodeP& n, const std::vector<size_t>& which, const Box3& box) = 0;
  // The shadow of the solid of `n` on z = 0 (geom/projection.hpp).
  virtual std::vector<Ring> shadow(const Program& prog, const NodeP& n) = 0;
  // Holes of the 2D outline an outline_cut node cuts (after its offset by g), grown by `grow` mm
  // into the ring: the generator fills them so no ancestor material is left floating inside.
  virtual std::vector<Ring> outline_holes(const Program& prog, const NodeP& outline_cut, double grow) = 0;
  // Inlets of the same outline before its offset narrower than `width`: what closing it by a
  // disc of that diameter adds, grown by `grow` mm (round). Ancestor material left in one would be
  // a strip that the parameters' motion makes narrower than the nozzle somewhere in the ranges.
  virtual std::vector<Ring> outline_inlets(const Program& prog, const NodeP& outline_cut, double width,
                                           double grow) = 0;
  // The same questions answered at other print parameter values (the same target, planned
  // alike), for decisions the .scad must keep across its Customizer ranges; owned by this one.
  virtual Geometry& at(const PrintParams& p) = 0;
};

}  // namespace popup90::csg
