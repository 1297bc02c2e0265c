// 3MF meshes in (the format PrusaSlicer and Printables use): every build item of the model part,
// its objects' meshes and components placed by their transforms, in millimetres.
#pragma once
#include <string>

#include "popup90/geom/mesh.hpp"

namespace popup90 {

// The triangles of all build items of a 3MF file, in mm (the model's `unit` applied). Throws Error
// saying what is wrong (not a zip, no model part, malformed XML, a bad index or number).
Mesh read_3mf(const std::string& path);

}  // namespace popup90
