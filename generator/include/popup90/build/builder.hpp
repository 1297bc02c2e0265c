// Paper §5: slabs, bevels, hinge webs, outline trimming, cut-outs, spatial segmentation and
// relief, as one CSG program. Decisions OpenSCAD cannot take (fallbacks, islands, hole fills)
// are taken here by evaluating sub-trees with the native engine, and written as comments.
#pragma once
#include <functional>
#include <memory>
#include <string>

#include "popup90/csg/csg.hpp"
#include "popup90/geom/mesh.hpp"

namespace popup90 {

// One PatchSolid per patch (base wall and floor first, then V and H of each component in
// design order). `target`: the placed target mesh, or null for a planar pop-up. The design is
// assumed to pass check_constraints().
// `engine`, if given, receives the native engine the decisions were taken with: its cache holds
// most of the print already (rebind it to the program where the program ends up).
class NativeEngine;
csg::Program build_program(const Design& d, const Kinematics& k, const Mesh* target = nullptr,
                           std::shared_ptr<NativeEngine>* engine = nullptr,
                           const std::function<void(const std::string&)>& progress = {});

}  // namespace popup90
