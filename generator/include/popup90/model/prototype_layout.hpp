// Import of the authors' prototype layout file (prototype-analysis §1.3).
#pragma once
#include <string>
#include <vector>

#include "popup90/model/design.hpp"

namespace popup90 {

// Reads LAYOUT.txt (one component per line, "key value" fields separated by '/', lengths in the
// prototype's unit) and returns a design with the given base (mm) and lengths multiplied by
// `scale`. The base size is not in the file, so it must be given. Inconsistent redundant fields
// (v rel_org.y vs h w, ...) are reported in `warnings`; the V-face values win.
Design import_prototype_layout(const std::string& path, const Base& base, double scale,
                               std::vector<std::string>* warnings = nullptr);

}  // namespace popup90
