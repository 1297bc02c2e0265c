// Paper §5 for planar pop-ups: slabs, bevels, hinge webs and cut-outs as a CSG program.
#pragma once
#include "popup90/csg.hpp"

namespace popup90 {

// Builds one PatchSolid per patch (base wall and floor first, then V and H of each component in
// design order). The design is assumed to pass check_constraints().
csg::Program build_planar(const Design& d, const Kinematics& k);

}  // namespace popup90
