// The design-loop subcommands of the popup90 CLI (init, add, resize, move, delete, list, watch).
// main.cpp parses the arguments into these structs; each function returns the exit code.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "popup90/base/process.hpp"
#include "popup90/model/design.hpp"
#include "popup90/model/profiles.hpp"

namespace popup90::cli {

// Exit codes: 0 ok, 1 the design violates constraints or the output failed validation,
// 2 bad input or a failing tool.
constexpr int kViolations = 1, kBadInput = 2;

struct InitArgs {
  std::string out, target, up = "z", name, base;  // base "U,H,D" for a design without target
  double scale = 1, margin = 5, behind = 0.4;
  bool force = false, allow_invalid = false;
};
int init(const InitArgs& a);
// "U,H,D" of --base (init, import-layout): three lengths > 0, in mm.
Base parse_base(const std::string& text);

struct EditArgs {
  std::string design;
  bool allow_invalid = false;
  // add
  std::string on;
  std::optional<double> at, width, height, depth;
  // resize / move / delete
  int id = 0;
  std::optional<double> dx, x;
};
int add(const EditArgs& a);
int resize(const EditArgs& a);
int move(const EditArgs& a);
int remove(const EditArgs& a);  // popup90 delete
int list(const std::string& design);

struct WatchArgs {
  std::string design, out, profile;
  std::vector<std::string> defines;
  bool standalone = false, force = false;
  int count = 0;          // stop after this many updates (0: never)
  double interval = 0.2;  // seconds between looks at the files
};
int watch(const WatchArgs& a);

// Tuning for a printer and filament (paper §3.2): the hinge test plate and saved profiles.
struct CalibrateArgs {
  std::string out, T = "1:0.5:3", g_f = "0.1:0.2:0.7", profile, openscad, bed;
  std::optional<double> T_f, g, piece_T, piece_g_f;  // unset: the profile's, else popup90's defaults
  double width = 24, length = 14, label = 0.4, timeout = kDefaultToolTimeout;
  bool force = false, preview = false, slice = false, quiet = false;
};
int calibrate(const CalibrateArgs& a);

struct ProfileArgs {
  std::string name;
  std::optional<double> T, T_f, g, g_f, nozzle;
};
int profile_save(const ProfileArgs& a);
int profile_list();
int profile_delete(const std::string& name);
// `--profile NAME` of calibrate: the profile's values into the overrides where they are not set
// already; "" does nothing.
void apply_named_profile(const std::string& name, std::map<std::string, double>& overrides);
// The print parameters of generate, render, check, verify, watch: the -D definitions, then the
// values of `--profile` where -D did not set them.
std::map<std::string, double> overrides_of(const std::vector<std::string>& defines, const std::string& profile);
// The saved profiles, offered as Customizer parameter sets beside a generated file; a profiles
// file that cannot be read only costs a warning here (it matters only with --profile).
std::vector<Profile> parameter_set_profiles();

// Text for the terminal: control characters but newlines and tabs escaped (\x1b), so nothing a
// file said can drive the terminal, and a NUL does not cut it short.
std::string terminal_text(const std::string& s);
// "popup90: MESSAGE" on stderr, as terminal_text.
void print_error(const std::string& message);

}  // namespace popup90::cli
