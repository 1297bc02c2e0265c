// A plain triangle mesh at the boundaries (STL in and out) and the checks every output passes:
// closed, 2-manifold, consistently oriented, one connected component.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "popup90/geom/vec.hpp"

namespace popup90 {

struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;
};

// Reads ASCII or binary STL; vertices with identical coordinates are merged.
Mesh read_stl(const std::string& path);
// Writes binary STL through a temporary file and a rename.
void write_stl_binary(const std::string& path, const Mesh& m);

// The mesh as an STL stores it: coordinates rounded to float, identical positions merged,
// triangles that collapse dropped. Outputs are validated in this form.
Mesh as_stored(const Mesh& m);

struct MeshReport {
  size_t vertices = 0, triangles = 0;
  size_t boundary_edges = 0;        // used by one triangle
  size_t nonmanifold_edges = 0;     // used by more than two
  size_t misoriented_edges = 0;     // two uses in the same direction
  size_t nonmanifold_vertices = 0;  // more than one fan of triangles around the vertex
  size_t degenerate_triangles = 0;
  size_t components = 0;  // connected through shared vertices
  double volume = 0;      // signed; > 0 for outward orientation
  Box3 bbox;
  bool closed_manifold() const {
    return boundary_edges == 0 && nonmanifold_edges == 0 && misoriented_edges == 0 && nonmanifold_vertices == 0;
  }
  std::string summary() const;
};

MeshReport analyze(const Mesh& m);

// The connected components (through shared vertices) as meshes of their own, in the order of
// their first triangle.
std::vector<Mesh> split_components(const Mesh& m);

// Material intervals [z0, z1] along the vertical line through (x, y), by the crossing direction
// of each face (so duplicated faces of a non-manifold mesh count once).
std::vector<std::pair<double, double>> z_intervals(const Mesh& m, double x, double y);
// The same for many lines through one mesh (printability's thousands along the hinges): the
// triangles binned by their extent once. `m` must outlive it.
class ZRays {
 public:
  explicit ZRays(const Mesh& m);
  std::vector<std::pair<double, double>> at(double x, double y) const;

 private:
  struct Index;
  std::shared_ptr<const Index> index_;
};

// Voxel comparison at resolution h (voxel centres inside each solid by vertical rays):
// intersection over union of the two solids, and the voxel counts.
struct VoxelCompare {
  double iou = 0;
  size_t a = 0, b = 0, both = 0;
};
VoxelCompare voxel_compare(const Mesh& a, const Mesh& b, double h);

// The bounding box of the mesh's vertices (no other analysis; empty mesh: min > max).
Box3 vertex_bounds(const Mesh& m);

// Occupancy of a closed mesh on an h-grid of nx × ny × nz cells from `origin` (a cell is full
// when its centre is inside, by the vertical ray through it, as voxel_compare counts).
struct VoxelGrid {
  Vec3 origin{0};
  double h = 1;
  size_t nx = 0, ny = 0, nz = 0;
  std::vector<uint8_t> full;  // [(ix * ny + iy) * nz + iz]
  bool at(size_t ix, size_t iy, size_t iz) const { return full[(ix * ny + iy) * nz + iz] != 0; }
};
VoxelGrid voxelize(const Mesh& m, const Vec3& origin, double h, size_t nx, size_t ny, size_t nz);

// Volumes by vertical rays through the centres of an h × h grid over `box` (exact in z, clipped
// to the box): of A (the union of the meshes `a`), of B, and of A ∩ B.
struct OverlapVolumes {
  double a = 0, b = 0, both = 0;
};
OverlapVolumes overlap_volumes(const std::vector<const Mesh*>& a, const Mesh& b, const Box3& box, double h);

}  // namespace popup90
