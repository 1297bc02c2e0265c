// Automatic layout (issue 16; ../shared/reference/autolayout-notes.md §4): a component tree for a
// placed target, found on a voxel model of it, never by the exact engine. Per x-column of the
// base the model knows, for every V plane depth and H plane height, how much front-visible
// surface (SPEC §7's samples) the patch's relief would carry and how deep that relief would be;
// a 1-D segmentation DP along the fold picks the components of one fold (disjoint x segments,
// one corner each), and runs again on each new H fold for the components standing on it.
// The print-height cap holds by construction (every relief no deeper than the cap allows); the
// constraints of model/constraints.hpp are kept by the candidate sets and checked afterwards.
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "popup90/geom/mesh.hpp"
#include "popup90/model/design.hpp"
#include "popup90/model/design_edit.hpp"

namespace popup90::layout {

struct Options {
  int max_components = 12;
  double ratio_cap = 0.35;  // flat print height / target height (Table 1)
  double voxel = 0;         // mm; 0: the base's largest side / 150, at least 0.5
  size_t samples = 50000;   // surface samples (SPEC §7)
  double corners = 3000;    // about as many candidate corners per fold (fewer: faster, coarser)
  uint64_t seed = 1;
  int levels = 3;      // root components, then components on their H folds, and so on
  bool bound = true;   // compute Proposal::bound
  int confirm = 2;     // auto choosing the orientation: the best this many confirmed by the pipeline
  double seconds = 0;  // > 0: confirm up to 4 while the time lasts (the result depends on the machine)
};

// One component of a proposal, with what the model expects of it.
struct Planned {
  Component c;
  double gain = 0;    // share of the front-visible surface it adds (its own less what its parent loses)
  double relief = 0;  // its deepest relief (mm)
  bool leaf = true;
  bool kept = false;  // one of Around::kept, as it was
};
struct Proposal {
  std::vector<Planned> components;  // parents before children; ids 1, 2, ... in this order
  double front = 0;                 // predicted front coverage
  // What no tree can beat at the height cap: the per-slab optimal staircase (notes §4.9) of the
  // same samples, at SPEC §7's 1 mm (-1: not computed).
  double bound = -1;
  double relief = 0;         // deepest relief (mm): the print is T + relief tall
  double target_height = 0;  // of the target within the base box (mm)
  double voxel = 0;
  size_t front_samples = 0;
};

// What a search lays out around (auto --keep, add --auto): components it keeps as they are, and
// the one fold it fills (default: every fold, the kept components' too).
struct Around {
  std::vector<Component> kept;  // each with its parent (or on the base), parents first
  std::optional<FoldRef> fold;
  int fold_levels = 2;  // on `fold`: components, and components on their folds
};

// `d`: base, target placement and print parameters (its components are ignored: `around` says
// which stay); `target`: the placed target (load_target(d)). New components get ids above the
// kept ones'. Options::max_components counts the new ones. Deterministic for the same inputs.
Proposal propose(const Design& d, const Mesh& target, const Options& o = {}, const Around& around = {});

}  // namespace popup90::layout
