// The popup90 command line: one file per command group registers its subcommands and runs them;
// main.cpp only dispatches. All terminal output of popup90 is written here, in app/.
#pragma once
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "popup90/model/design.hpp"
#include "popup90/model/profiles.hpp"

namespace popup90::cli {

// Exit codes: 0 ok, 1 the design violates constraints or the output failed validation,
// 2 bad input or a failing tool.
constexpr int kViolations = 1, kBadInput = 2;

// The command the arguments chose, run once they are all parsed; returns the exit code.
using Command = std::function<int()>;
inline void on_run(CLI::App* sub, Command& chosen, Command run) {
  sub->callback([&chosen, run] { chosen = run; });
}

void add_design_commands(CLI::App& app, Command& chosen);  // check, verify, generate, render
void add_edit_commands(CLI::App& app, Command& chosen);    // init, import-layout, add, resize, move, delete, list
void add_watch_command(CLI::App& app, Command& chosen);    // watch
void add_tune_commands(CLI::App& app, Command& chosen);    // calibrate, profile save | list | delete
void add_auto_command(CLI::App& app, Command& chosen);     // auto

// How init and auto place a target mesh in a new design.
struct TargetPlacement {
  std::string target, up = "z";
  double scale = 1, margin = 5, behind = 0.4;
  std::optional<double> size;  // largest extent in mm (instead of scale)
  std::vector<double> rotate;  // rx, ry, rz degrees
  bool no_repair = false;
};
void add_placement_options(CLI::App* sub,
                           TargetPlacement& t);  // --up --rotate --scale --size --margin --behind --no-repair
// A design for `out` (named `name`, or after the file) with its base fitted to the target placed
// as `t` (no components); `placed` (if given) says how it was placed.
Design design_for_target(const std::string& out, const std::string& name, const TargetPlacement& t,
                         std::string* placed = nullptr);
// The mesh at `mesh` (as the command line names it) as a design file at `design` stores it:
// relative to the design's folder when it can be, so the folder can move; else absolute.
std::string target_file_for(const std::string& mesh, const std::string& design);

inline constexpr const char* kProfileHelp =
    "apply a saved print-parameter profile (popup90 profile list); -D wins over it";
// "U,H,D" of --base (init, import-layout): three lengths > 0, in mm.
Base parse_base(const std::string& text);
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
