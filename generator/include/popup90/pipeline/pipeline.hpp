// The one pipeline: design file -> checked design -> CSG program -> .scad -> openscad -> STL.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "popup90/base/process.hpp"
#include "popup90/base/progress.hpp"
#include "popup90/build/builder.hpp"
#include "popup90/csg/csg.hpp"
#include "popup90/geom/mesh.hpp"
#include "popup90/model/constraints.hpp"
#include "popup90/model/design.hpp"
#include "popup90/model/kinematics.hpp"
#include "popup90/model/profiles.hpp"
#include "popup90/model/target_mesh.hpp"
#include "popup90/native/native_engine.hpp"
#include "popup90/verify/fold_check.hpp"
#include "popup90/verify/printability.hpp"

namespace popup90 {

// A design with its derived geometry. `overrides` ("T" -> 3.0, ...) replace print parameters,
// as openscad's -D would.
struct Prepared {
  Design design;
  Kinematics kin;
  std::optional<Mesh> target;  // placed, cleaned target mesh
  TargetInfo target_info;
  std::vector<Violation> violations;
  csg::Program program;
  BuildNotes notes;                      // what the builder decided (fallbacks, islands, reliefs)
  double min_length = 0;                 // shortest patch / free length (T must not exceed it)
  std::shared_ptr<NativeEngine> engine;  // answered the builder's questions; renders natively
};
enum class Upto { checks, program };
// The last target prepare() read, for the next call (watch): while the file (path, size,
// modification time) and its placement in the base stay the same, it is not read and cleaned again.
struct TargetCache {
  std::string key;
  Mesh mesh;
  TargetInfo info;
};
// Loads the design and its target and checks the constraints; with Upto::program also builds the
// CSG program (the generator's decisions), telling `progress` (null: nobody) what it builds.
Prepared prepare(const std::string& design_path, const std::map<std::string, double>& overrides = {},
                 Progress* progress = nullptr, Upto upto = Upto::program, TargetCache* targets = nullptr);
// The same for a design in memory (its print parameters checked; source_path places its target).
Prepared prepare(Design d, Progress* progress = nullptr, Upto upto = Upto::program, TargetCache* targets = nullptr);
// The patch bodies the native engine evaluates, posed at θ (90: the designed state).
std::vector<Mesh> posed_bodies(const Prepared& p, double theta);
// Builds p.program (what prepare does with Upto::program) and gives p its native engine: `reuse`
// if it serves the design's print parameters and target (watch: the solids of the last build that
// an edit did not change are found again), else a new one.
void build(Prepared& p, Progress* progress = nullptr, std::shared_ptr<NativeEngine> reuse = nullptr);

struct GenerateOptions {
  std::string out_dir;
  bool standalone = false;
  bool force = false;             // overwrite a .scad (or popup90.scad, NAME.json) the user edited or owns
  std::vector<Profile> profiles;  // the saved profiles, offered as Customizer parameter sets
};
struct Generated {
  std::string scad;                // OUT/NAME.scad
  std::vector<std::string> files;  // every file written (created or changed; unchanged ones are left alone)
};
// Writes OUT/NAME.scad (and OUT/popup90.scad unless standalone, OUT/NAME.target.stl for a
// target) and OUT/NAME.json, the Customizer's parameter sets: "design" (the design's print
// parameters) and every profile. All of them or none (output_set.hpp): a file popup90 must not
// replace (edited, not its own, the input design) is refused before anything is written.
Generated generate(const Prepared& p, const GenerateOptions& o);

// What `popup90 verify` (and render --verify) measures.
struct Verification {
  FoldCheck fold;
  Printability print;
  bool ok() const { return fold.ok() && print.ok(); }
};

struct RenderOptions {
  std::string stl_path;
  std::string engine = "openscad";  // openscad | native
  std::string openscad;             // explicit binary, or "" for PATH
  std::string part = "print";
  double theta = 90;
  std::vector<std::string> defines;  // passed to openscad as -D; print parameters among them must
                                     // also be given to prepare(), whose geometry the native engine renders
  bool standalone = false;
  bool force = false;
  std::vector<Profile> profiles;         // as GenerateOptions::profiles
  Progress* progress = nullptr;          // what the render is doing (null: nobody is told)
  bool verify = false;                   // print part: run the fold check into the report
  bool slice = false;                    // print part: slice with prusa-slicer (NAME.gcode) into the report
  bool previews = false;                 // print part: NAME.folded.png, NAME.135.png, NAME.print.png (openscad)
  int frames = 0;                        // with previews: NAME.fold_000.png ... (that many, 180° to 90°)
  double timeout = kDefaultToolTimeout;  // seconds each external tool may run (0: no limit)
};
struct RenderResult {
  std::string engine;
  std::string scad_path;
  std::string svg_path;                      // the flat pattern (print part)
  std::string threemf_path, report_path;     // NAME.3mf, NAME.report.md (and .json) beside the STL
  std::optional<Verification> verification;  // with verify
  std::vector<std::string> slicer_problems;  // with slice: what the slicer complained about
  std::vector<std::string> pngs;             // with previews
  std::string openscad_version;
  double seconds = 0;      // the engine's time
  std::string print_note;  // native: what it did to keep the STL a closed manifold (NativeEngine::print_note)
  MeshReport report;
  std::vector<std::string> files;  // every file written
};
// Generates the .scad beside the STL, renders it, validates the mesh (print part: closed,
// manifold, one component, bed at z = 0; from openscad also the same solid as the native engine
// makes, folded: the same extent as the posed patch bodies) and writes it as binary STL with the
// products. All outputs or none: on any failure or refusal the earlier outputs stay as they were.
RenderResult render(const Prepared& p, const RenderOptions& o);
// Throws on options render() would refuse (call it before the expensive prepare()).
void check_options(const RenderOptions& o);

// `popup90 verify`: the fold check (fold_check.hpp) on the patch bodies the native engine
// evaluates, and the printability of the print it renders (printability.hpp).
FoldCheck fold_check(const Prepared& p, const FoldCheckOptions& o = {});
Verification verify(const Prepared& p, const FoldCheckOptions& o = {});

// `popup90 verify --ranges`: the program decided at the design's values (p.program), rendered
// natively at every value the .scad's Customizer sliders offer (p.program.ranges), one parameter
// at a time, and with every parameter at its low end, at its high end, and crossed (T, T_f low
// with g, g_f high; and back): what a maker gets from `openscad -D ...` on the generated file.
struct RangeSample {
  std::string what;  // "T = 1.8", "every parameter at its low end"
  PrintParams params;
  bool corner = false;  // every parameter at an end of its range (else one moved alone)
  MeshReport mesh;      // the stored print
  Printability print;
};
// The samples, not yet rendered (mesh and print empty).
std::vector<RangeSample> range_samples(const Prepared& p);
std::vector<RangeSample> verify_ranges(const Prepared& p, Progress* progress = nullptr);

// Parses "NAME=VALUE" -D definitions: print parameters go to `overrides`, all are passed on.
void parse_define(const std::string& def, std::map<std::string, double>& overrides);

}  // namespace popup90
