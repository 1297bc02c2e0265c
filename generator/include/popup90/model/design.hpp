// The design: a tree of pop-up components over a base (SPEC §2).
#pragma once
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "popup90/geom/vec.hpp"

namespace popup90 {

// Which concave fold of its parent a component straddles.
// base: the base fold (parent 0 only); vertical: the fold at the foot of the parent's
// vertical patch; horizontal: the fold at the back of the parent's horizontal patch.
enum class FoldKind { base, vertical, horizontal };

const char* to_string(FoldKind k);

struct Base {
  double width = 0;   // U, along X
  double height = 0;  // H, wall height
  double depth = 0;   // D, floor depth
};
// The height of what of a target (its placed bounding box) stands within the base box: Table 1's
// target height, the height the print-height ratio divides by.
double height_in_base(const Box3& target, const Base& b);

struct Target {
  std::string file;  // as written in the design (relative to the design file)
  double scale = 1.0;
  std::string up = "z";  // the mesh's axis that points up: "x", "-x", "y", "-y", "z" or "-z"
  std::array<double, 3> translate{0, 0, 0};
  bool repair = true;                     // an open or self-intersecting mesh is repaired (false: refused)
  std::array<double, 3> rotate{0, 0, 0};  // degrees about x, then y, then z, about the mesh's bbox centre
};
// The signed axes a target's `up` may name, and whether `up` is one of them.
inline const std::vector<std::string> kUpAxes{"x", "-x", "y", "-y", "z", "-z"};
bool valid_up_axis(const std::string& up);

// Print parameters (paper §3.2), millimetres.
struct PrintParams {
  double T = 2.0;       // patch thickness
  double T_f = 0.2;     // hinge web thickness
  double g = 0.5;       // gap between disconnected patches
  double g_f = 0.5;     // hinge gap
  double nozzle = 0.4;  // nozzle diameter: minimum width and fold length
  std::array<double, 3> bed{220, 220, 250};
};

// The print parameters by name, as -D, profiles and OpenSCAD parameter sets give them:
// "T", "T_f", "g", "g_f", "nozzle" (the bed is not among them).
const std::vector<std::string>& print_param_names();
std::map<std::string, double> print_values(const PrintParams& p);
// Sets the named parameters; names not among print_param_names() are ignored.
void set_print_values(PrintParams& p, const std::map<std::string, double>& values);
// What popup90 accepts for a print parameter: a tiny or huge value is a typo (g_f = 1e-320 would
// print a hinge gap that never opens), refused wherever it comes from (design, -D, profile).
// "" when `v` is in range, else why not: "1e-320 mm is below 0.05 mm, the smallest hinge gap ...".
std::string print_value_problem(const std::string& name, double v);
// Error "WHERE: ..." when a value is out of range or T_f is not below T.
void check_print_params(const PrintParams& p, const std::string& where);

struct Component {
  int id = 0;
  int parent = 0;
  FoldKind fold = FoldKind::base;
  double x = 0;       // offset along the parent fold from the parent's left end
  double width = 0;   // u
  double height = 0;  // a, height of the vertical patch
  double depth = 0;   // b, depth of the horizontal patch
};

struct Design {
  std::string name;
  Base base;
  std::optional<Target> target;
  PrintParams print;
  std::vector<Component> components;  // parents before children (sorted on load)
  std::string source_path;            // file it was read from, for messages

  const Component* find(int id) const;
};

// Design lengths live on a binary grid of 1/4096 mm (0.24 µm): sums of a few of them are exact
// in double arithmetic, so fold lines reached through different patches coincide exactly in
// every engine (no slivers where patches meet).
constexpr double kLengthGrid = 4096.0;
// Component ids are 1 .. kMaxComponentId.
constexpr int kMaxComponentId = 1000000000;
// A design's name names its output files: NAME.fold_000.png must fit a file name's 255 bytes.
constexpr size_t kMaxNameLength = 200;
double quantize(double v);

}  // namespace popup90
