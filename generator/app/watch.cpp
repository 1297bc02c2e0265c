// popup90 watch: regenerate OUT/NAME.scad and OUT/NAME.check.txt whenever the design or its target
// changes, so OpenSCAD's "Automatic Reload and Preview" follows every edit. The files are polled
// (editors replace files by rename, which inotify watches on the file itself would lose).
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <thread>

#include <unistd.h>

#include "commands.hpp"
#include "options.hpp"
#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"
#include "popup90/base/output_set.hpp"
#include "popup90/model/profiles.hpp"
#include "popup90/pipeline/pipeline.hpp"
#include "terminal.hpp"

namespace fs = std::filesystem;

namespace popup90::cli {

namespace {

struct WatchArgs {
  std::string design, out, profile;
  std::vector<std::string> defines;
  bool standalone = false, force = false;
  int count = 0;          // stop after this many updates (0: never)
  double interval = 0.2;  // seconds between looks at the files
};

// What identifies a version of a file: modification time and size (missing: empty).
using Stamp = std::pair<long long, long long>;
Stamp stamp(const std::string& path) {
  std::error_code ec;
  const auto t = fs::last_write_time(path, ec);
  if (ec) return {0, -1};
  const auto size = fs::file_size(path, ec);
  return {t.time_since_epoch().count(), ec ? -1 : static_cast<long long>(size)};
}

std::string now() {
  const std::time_t t = std::time(nullptr);
  char buf[16];
  std::strftime(buf, sizeof buf, "%H:%M:%S", std::localtime(&t));
  return buf;
}

struct Update {
  std::vector<std::string> lines;  // the check result, as printed and written to NAME.check.txt
  std::string target;              // resolved target file, when the design names one
  std::string name;
  int rc = kBadInput;  // of this update: 0 written, 1 violations, 2 bad input
};

// `engine` carries the solids of the last update to the next (an edit re-evaluates only the nodes
// it changed, csg/node_key.hpp), `targets` the target as read and cleaned.
Update regenerate(const WatchArgs& a, const std::map<std::string, double>& overrides,
                  std::shared_ptr<NativeEngine>& engine, TargetCache& targets) {
  Update u;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    // Freed at the end of each update: a watch session runs for hours.
    auto p = std::make_unique<Prepared>(prepare(a.design, overrides, nullptr, Upto::checks, &targets));
    u.name = p->design.name;
    if (p->target) u.target = p->target_info.path;
    u.lines = violation_lines(a.design, p->violations);
    if (!p->violations.empty()) {
      u.lines.push_back(a.design + ": " + std::to_string(p->violations.size()) + " constraint violation" +
                        (p->violations.size() == 1 ? "" : "s") + "; " + a.out + "/" + u.name + ".scad not updated");
      u.rc = kViolations;
      return u;
    }
    TerminalProgress progress;
    build(*p, &progress, engine);
    engine = p->engine;
    engine->forget_unused();
    std::string warning;
    const std::vector<Profile> profiles = profiles_for_parameter_sets(&warning);
    if (!warning.empty())
      u.lines.push_back("warning: " + warning + "; the parameter sets list only the design's values");
    const std::string scad = generate(*p, {a.out, a.standalone, a.force, profiles}).scad;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const size_t n = p->design.components.size();
    char buf[64];
    std::snprintf(buf, sizeof buf, " (%.2f s)", s);
    u.lines.push_back(a.design + ": " + std::to_string(n) + " component" + (n == 1 ? "" : "s") +
                      ", all constraints hold; wrote " + scad + buf);
    u.rc = 0;
  } catch (const Error& e) {
    u.lines.push_back(e.what());
  }
  return u;
}

}  // namespace

int watch(const WatchArgs& a) {
  const std::map<std::string, double> overrides = overrides_of(a.defines, a.profile);
  ensure_directory(a.out);
  std::fprintf(stderr,
               "popup90: watching %s (and its target); OUT %s. Open %s/NAME.scad in OpenSCAD with "
               "Design > Automatic Reload and Preview. Ctrl-C stops.\n",
               a.design.c_str(), a.out.c_str(), a.out.c_str());
  Stamp design_seen{0, -2}, target_seen{0, -2};
  std::string target;
  const auto pause = std::chrono::duration<double>(a.interval);
  int rc = 0;
  std::shared_ptr<NativeEngine> engine;
  TargetCache targets;
  for (int updates = 0; a.count == 0 || updates < a.count;) {
    const Stamp ds = stamp(a.design), ts = target.empty() ? Stamp{0, -1} : stamp(target);
    if (ds == design_seen && ts == target_seen) {
      std::this_thread::sleep_for(pause);
      continue;
    }
    // An editor may still be writing: wait until the design file holds still.
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (stamp(a.design) != ds) continue;
    design_seen = ds;
    const Update u = regenerate(a, overrides, engine, targets);
    if (!u.target.empty()) target = u.target;
    target_seen = target.empty() ? Stamp{0, -1} : stamp(target);
    for (const auto& l : u.lines) std::printf("[%s] %s\n", now().c_str(), terminal_text(l).c_str());
    std::fflush(stdout);
    if (!u.name.empty()) {
      std::string text;
      for (const auto& l : u.lines) text += l + "\n";
      try {  // an output like any other: never over the design or its target
        OutputSet out(a.out, {{a.design, "the design file"}, {target, "the target mesh"}});
        out.plan(u.name + ".check.txt");
        write_file_atomic(out.staged(u.name + ".check.txt"), text);
        out.commit();
      } catch (const Error& e) {
        print_error(e.what());
      }
    }
    ++updates;
    rc = u.rc;
  }
  return rc;  // of the last update (with --count)
}

void add_watch_command(CLI::App& app, Command& chosen) {
  const auto wa = std::make_shared<WatchArgs>();
  auto* wat = app.add_subcommand(
      "watch", "regenerate OUT/NAME.scad and the check result whenever the design or its target changes");
  wat->add_option("design", wa->design, "the *.popup.json design")->required();
  wat->add_option("-o,--output", wa->out, "output folder")->required();
  wat->add_option("-D", wa->defines, "override a print parameter, e.g. -D T=3");
  wat->add_option("--profile", wa->profile, kProfileHelp);
  wat->add_flag("--standalone", wa->standalone, "inline the library into the .scad");
  wat->add_flag("--force", wa->force, "overwrite a .scad you edited");
  wat->add_option("--count", wa->count, "stop after this many updates (default: run until Ctrl-C)")
      ->check(non_negative());
  wat->add_option("--interval", wa->interval, "seconds between looks at the files (default 0.2)")
      ->check(between(0.01, 60));
  on_run(wat, chosen, [wa] { return watch(*wa); });
}

}  // namespace popup90::cli
