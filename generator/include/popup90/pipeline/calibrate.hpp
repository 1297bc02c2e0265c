// The hinge test plate of `popup90 calibrate`: the experiment of paper §3.2 (Fig. 5) as one
// print. One piece per (T, g_f) pair of two sweeps, each two patches joined by a concave hinge web
// exactly as popup90 builds it, plus one convex-fold piece and one g-gap flap; every piece is
// labelled with its values. Written as parametric OpenSCAD (templates/calibrate.scad.mustache,
// the same scad_lib modules as a pop-up) and rendered with the openscad CLI (text needs it).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "popup90/base/process.hpp"
#include "popup90/base/progress.hpp"
#include "popup90/geom/mesh.hpp"
#include "popup90/model/plate.hpp"
#include "popup90/model/profiles.hpp"
#include "popup90/products/slicer.hpp"

namespace popup90 {

struct CalibrateOptions {
  std::string out_dir;
  std::string openscad;                  // explicit binary, or "" for PATH
  std::vector<Profile> profiles;         // offered as Customizer parameter sets (calibrate.json)
  bool force = false;                    // overwrite a calibrate.scad the user edited
  bool preview = false;                  // also calibrate.png
  bool slice = false;                    // also calibrate.gcode (PrusaSlicer, templates/prusaslicer-tpu.ini)
  Progress* progress = nullptr;          // what it is doing (null: nobody is told)
  double timeout = kDefaultToolTimeout;  // seconds each tool may run (0: no limit)
};
struct CalibrateResult {
  std::string scad, stl, png;
  std::optional<SliceRun> slice;  // with CalibrateOptions::slice
  MeshReport report;
  std::string openscad_version;
  double seconds = 0;              // openscad's time
  std::vector<std::string> files;  // every file written
};
// Writes OUT/calibrate.scad, OUT/popup90.scad and OUT/calibrate.json, renders OUT/calibrate.stl
// with openscad and keeps it only if it is one closed manifold per piece, on the bed and within
// it. Error (no STL left behind) otherwise.
CalibrateResult calibrate(const Plate& p, const CalibrateOptions& o);

}  // namespace popup90
