// The native engine: evaluates the same CSG tree the .scad describes with exact CGAL booleans
// (corefinement on an exact kernel), for speed, for the generator's geometric decisions and for
// cross-checking openscad.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "popup90/csg/csg.hpp"
#include "popup90/csg/geometry.hpp"
#include "popup90/geom/mesh.hpp"

namespace popup90 {

// An exact solid (closed, oriented triangle mesh on an exact kernel); cheap to copy.
class Solid {
 public:
  struct Impl;
  Solid();
  explicit Solid(std::shared_ptr<const Impl> p);
  bool empty() const;
  size_t triangles() const;
  Mesh mesh() const;  // rounded to double
  Box3 bbox() const;
  double volume() const;
  std::vector<Solid> components() const;  // connected pieces
  const Impl& impl() const { return *p_; }

 private:
  std::shared_ptr<const Impl> p_;
};

// Evaluates programs against one target at one set of print parameters. It keeps the solids it
// made, keyed by node content (csg/node_key.hpp), across programs: the builder's decisions, the
// final render and the next edit's rebuild share them. It holds no program between calls.
class NativeEngine final : public csg::Geometry {
 public:
  // `target`: the placed target mesh (90° frame), or null for planar designs.
  NativeEngine(const PrintParams& params, const Mesh* target);
  ~NativeEngine() override;
  NativeEngine(const NativeEngine&) = delete;
  NativeEngine& operator=(const NativeEngine&) = delete;
  // Whether this engine evaluates programs at `params` against `target` (same placed mesh).
  bool serves(const PrintParams& params, const Mesh* target) const;

  Solid eval(const csg::Program& prog, const csg::NodeP& n);
  // The print solid: all patches flat, united, translated by +T (bed at z = 0).
  Mesh print(const csg::Program& prog, const std::function<void(size_t done, size_t total)>& progress = {});
  // What the last print() did to keep its STL a closed manifold ("": nothing), with how far it
  // moved the surface: said to the user beside the print.
  const std::string& print_note() const { return print_note_; }
  // Drops the solids no question used since the last call (after an edit: those of nodes it
  // replaced); returns how many are kept.
  size_t forget_unused();
  // How many solids this engine computed (not found in its cache) so far.
  size_t computed() const;

  // csg::Geometry: the builder's questions.
  void plan_target(const std::vector<csg::Interval>& x_ranges) override;
  std::vector<Box3> pieces(const csg::Program& prog, const csg::NodeP& n) override;
  double volume(const csg::Program& prog, const csg::NodeP& n) override;
  std::vector<csg::Interval> x_cover(const csg::Program& prog, const csg::NodeP& n, const Box3& box) override;
  bool pieces_meet(const csg::Program& prog, const csg::NodeP& n, const std::vector<size_t>& which,
                   const Box3& box) override;
  std::vector<Ring> shadow(const csg::Program& prog, const csg::NodeP& n) override;
  std::vector<Ring> outline_holes(const csg::Program& prog, const csg::NodeP& outline_cut, double grow) override;
  std::vector<Ring> outline_inlets(const csg::Program& prog, const csg::NodeP& outline_cut, double width,
                                   double grow) override;
  NativeEngine& at(const PrintParams& p) override;

  struct State;

 private:
  std::unique_ptr<State> st_;
  std::string print_note_;
  std::vector<csg::Interval> planned_;                 // plan_target's ranges, for at()
  std::vector<std::unique_ptr<NativeEngine>> others_;  // at(): engines at other values
};

}  // namespace popup90
