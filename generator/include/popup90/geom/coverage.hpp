// Surface coverage (SPEC §7): how much of a target's surface a pop-up folded to 90° reproduces,
// the fidelity figure of the report and the objective of automatic layout. Plain geometry (no
// CGAL): uniform grids over the meshes' triangles.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "popup90/geom/mesh.hpp"

namespace popup90 {

struct SurfaceCoverage {
  size_t samples = 0;                   // drawn on the target's surface, uniformly by area
  size_t in_base = 0, covered = 0;      // of them inside the base box; of those, within `within` of the pop-up
  size_t front = 0, front_covered = 0;  // of those in the base box, the front-visible ones (facing -y, and
                                        // a ray toward -y does not meet the target again); of them, covered
  double within = 0;                    // mm
  double front_ratio() const { return front ? double(front_covered) / double(front) : 0; }
  double all_ratio() const { return in_base ? double(covered) / double(in_base) : 0; }
};

// Points drawn on `target` uniformly by area (fixed `seed`), those inside `base` kept, each
// with whether it is front-visible (as SurfaceCoverage counts them). `drawn` (if given): how many
// were drawn (`samples`, or 0 for a target without area).
struct SurfaceSample {
  Vec3 p;
  bool front = false;
  uint32_t triangle = 0;
};
std::vector<SurfaceSample> surface_samples(const Mesh& target, const Box3& base, size_t samples = 50000,
                                           uint64_t seed = 1, size_t* drawn = nullptr);

// `samples` points on `target` (fixed `seed`: the same figure every run), those inside `base`
// kept; covered when the surface of one of the `popup` meshes passes within `within` mm.
SurfaceCoverage surface_coverage(const Mesh& target, const std::vector<const Mesh*>& popup, const Box3& base,
                                 double within = 1.0, size_t samples = 50000, uint64_t seed = 1);

}  // namespace popup90
