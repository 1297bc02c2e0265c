// Paper §5: slabs, bevels, hinge webs, outline trimming, cut-outs, spatial segmentation and
// relief, as one CSG program. Decisions OpenSCAD cannot take (fallbacks, islands, hole fills)
// are taken here by asking a geometry oracle (csg/geometry.hpp) about sub-trees, and written as
// comments.
#pragma once
#include <functional>
#include <memory>
#include <string>

#include "popup90/csg/csg.hpp"
#include "popup90/csg/geometry.hpp"
#include "popup90/geom/mesh.hpp"

namespace popup90 {

// One PatchSolid per patch (base wall and floor first, then V and H of each component in
// design order). `target`: the placed target mesh, or null for a planar pop-up; with a target,
// `geometry` answers the decisions (the native engine: its cache then holds most of the print).
// The design is assumed to pass check_constraints().
csg::Program build_program(const Design& d, const Kinematics& k, const Mesh* target = nullptr,
                           csg::Geometry* geometry = nullptr,
                           const std::function<void(const std::string&)>& progress = {});

}  // namespace popup90
