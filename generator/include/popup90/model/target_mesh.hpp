// The target model: read through CGAL, checked, placed in the popped-up frame, written beside
// the .scad so an output folder is self-contained.
#pragma once
#include <string>
#include <vector>

#include "popup90/geom/mesh.hpp"
#include "popup90/model/design.hpp"

namespace popup90 {

struct TargetInfo {
  std::string path;  // resolved file
  size_t triangles = 0;
  std::vector<std::string> repairs;  // what was repaired (or simplified, if finer than 200k triangles), in order
  // The repair of an open or self-intersecting mesh ("": none was needed): "filled 2 holes",
  // "autorefined", "wrapped (alpha 1.5 mm, offset 0.2 mm)"; and the largest distance (mm, placed,
  // sampled at the repaired surface's vertices and face centres) from the repaired surface to the
  // original one.
  std::string repair;
  double repair_distance = 0;
  Box3 bbox;          // placed, mm
  double volume = 0;  // placed, mm³
};

// Targets above this many triangles are refused: one is simplified before the booleans see it,
// but reading and simplifying it costs time and memory in proportion (1M: see bench/RESULTS.md).
constexpr size_t kMaxTargetTriangles = 1000000;

// Reads STL (ASCII/binary), OFF, OBJ or PLY, resolved relative to the design file; applies
// scale, up and translate (SPEC §2). Throws Error saying what is wrong and how much (boundary
// edges, self-intersecting face pairs, ...) when the mesh does not bound a volume.
Mesh load_target(const Design& d, TargetInfo* info = nullptr);
// The same without requiring the target to meet the base box (popup90 init fits a base to it).
Mesh read_target(const Design& d, TargetInfo* info = nullptr);
// The extent (mm at scale 1) of the design's target file, rotated and up as the design says: what
// `init --size` scales to the size asked.
Vec3 target_extent(const Design& d);
// The placement's rotations: target.rotate (x, then y, then z, degrees), and the one taking the
// signed `up` axis to +z.
glm::dmat3 target_rotation(const Target& t);
Vec3 up_to_z(const std::string& up, const Vec3& p);
// The file the design's target names, resolved beside the design file itself (through links).
std::string target_path(const Design& d);

}  // namespace popup90
