// Rings on Clipper's integer grid (kClipperUnitsPerMm: 1e-6 mm) and back, and the offsets the
// layers make of them: one definition of the conversion and of the offset settings.
#pragma once
#include <polyclipping/clipper.hpp>

#include "popup90/geom/projection.hpp"

namespace popup90::clip {

ClipperLib::Path to_path(const Ring& r);
Ring to_ring(const ClipperLib::Path& p);

// `in` offset by `mm` (negative: shrunk). Mitred joins keep square and obtuse corners (OpenSCAD's
// offset(delta) mitres with limit 2); `limit` caps a sharp corner's mitre, `arc` (mm) is the
// tolerance of round joins.
ClipperLib::Paths offset(const ClipperLib::Paths& in, double mm, ClipperLib::JoinType join = ClipperLib::jtMiter,
                         double limit = 2.0, double arc = 0.001);

}  // namespace popup90::clip
