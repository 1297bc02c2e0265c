// 3MF output (3D Manufacturing Format: a zip with one mesh object, in millimetres), beside the STL.
#pragma once
#include <string>

#include "popup90/geom/mesh.hpp"

namespace popup90 {

// Writes `m` (welded, as stored) through a temporary file and a rename; `title` names the object.
void write_3mf(const std::string& path, const Mesh& m, const std::string& title);

}  // namespace popup90
