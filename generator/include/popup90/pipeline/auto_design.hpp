// `popup90 auto`: the layout search's proposal (layout/auto_layout.hpp) confirmed with the real
// pipeline: the constraints, the build, the fold check and the printability of the native print
// (one closed manifold piece), and the print-height cap on the print itself. What fails there is
// dropped (a leaf at a time, the one that adds least) until everything holds, and said.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "popup90/base/progress.hpp"
#include "popup90/geom/coverage.hpp"
#include "popup90/layout/auto_layout.hpp"
#include "popup90/model/design.hpp"
#include "popup90/verify/fold_check.hpp"

namespace popup90 {

struct AutoResult {
  Design design;                     // the confirmed tree (ids 1, 2, ... parents first)
  layout::Proposal proposal;         // what the search proposed
  std::vector<std::string> dropped;  // what the confirmation removed, and why
  SurfaceCoverage surface;           // of the confirmed pop-up (SPEC §7)
  double target_height = 0, print_height = 0;
  int fallbacks = 0;    // patches that kept their rectangle (the target would not trim them)
  FoldContact closest;  // the fold check's smallest clearance
  double search_seconds = 0, confirm_seconds = 0;
  int confirmations = 0;               // pipeline runs
  std::string orientation;             // what was chosen ("": as the design placed it)
  std::string orientations_confirmed;  // the ones the pipeline tried, with their front coverage
  int kept = 0, added = 0;             // components kept (Around) and new ones
  std::vector<int> added_ids;
  double ratio() const { return target_height > 0 ? print_height / target_height : 0; }
};

// How auto places the target when it chooses the orientation (init's --margin and --behind).
struct AutoPlacement {
  double margin = 5, behind = 0.4;
};
// The orientations auto tries: the six signed up axes, each with four facings (turns of 90°
// about it), as target.up and target.rotate.
struct Orientation {
  std::string up;
  std::array<double, 3> rotate{0, 0, 0};
  std::string str() const;  // "up y, turned 90 degrees"
};
std::vector<Orientation> orientations();

// `d`: a design with base, target and print parameters (components are replaced); its
// source_path places the target. With `choose`, the target's orientation is chosen too (each of
// orientations() scored on a coarse voxel model, the base fitted to each) and the base refitted.
// With `around`, d's placement is kept and the layout goes around its kept components (auto
// --keep) or fills one fold (add --auto); they are never dropped, and keep their ids.
// Throws Error when not even an empty layout (or the kept components alone) can be confirmed.
AutoResult auto_design(Design d, const layout::Options& o, const AutoPlacement* choose = nullptr,
                       Progress* progress = nullptr, const layout::Around& around = {});

}  // namespace popup90
