// The native engine: evaluates the same CSG tree the .scad describes with exact CGAL booleans
// (corefinement on an exact kernel), for speed, for the generator's geometric decisions and for
// cross-checking openscad.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "popup90/csg/csg.hpp"
#include "popup90/geom/mesh.hpp"

namespace ClipperLib {
struct IntPoint;
}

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

class NativeEngine {
 public:
  // `target`: the placed target mesh (90° frame), or null for planar designs.
  NativeEngine(const csg::Program& prog, const PrintParams& params, const Mesh* target);
  ~NativeEngine();
  // Points the engine at the same program after it moved (results stay cached by node).
  void rebind(const csg::Program& prog);

  Solid eval(const csg::NodeP& n);  // modules (call nodes) are evaluated once
  Solid eval_patch(size_t i);       // program.patches[i].body
  // The x ranges the program will meet the target in (one per component): lets the engine cut
  // the target into nested pieces once, so each region meets only the piece around it.
  void plan_target_crops(const std::vector<std::pair<double, double>>& x_ranges);
  // The print solid: all patches flat, united, translated by +T (bed at z = 0).
  Mesh print(const std::function<void(size_t done, size_t total)>& progress = {});

  Solid unite(const Solid& a, const Solid& b) const;
  Solid intersect(const Solid& a, const Solid& b) const;
  Solid subtract(const Solid& a, const Solid& b) const;
  Solid box(const Box3& b) const;
  // Holes of the 2D outline an outline-cut node cuts (after the offset by g), which the
  // generator fills so no ancestor material is left floating inside.
  std::vector<std::vector<std::array<double, 2>>> outline_holes(const csg::NodeP& outline_cut);

 private:
  std::vector<std::vector<ClipperLib::IntPoint>> outline_rings(const csg::Node& n);
  struct State;
  std::unique_ptr<State> st_;
};

}  // namespace popup90
