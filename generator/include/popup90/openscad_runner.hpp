// Runs the openscad CLI: finds it, knows its version and backends, reports its problems.
#pragma once
#include <string>
#include <vector>

namespace popup90 {

struct Openscad {
  std::string path;     // executable
  std::string version;  // "2021.01"
  bool manifold = false;  // `--backend=manifold` offered by its --help
};

// `explicit_path` empty: search PATH. Throws Error when missing or not runnable.
Openscad find_openscad(const std::string& explicit_path);

struct OpenscadRun {
  int exit_code = 0;
  double seconds = 0;
  std::string log;                    // stdout + stderr
  std::vector<std::string> problems;  // lines with ERROR: or WARNING:
};

// Runs openscad with `args` (the backend option is added when available). With `progress`, a
// status line with the elapsed time and openscad's latest stage is kept on stderr.
OpenscadRun run_openscad(const Openscad& o, std::vector<std::string> args, bool progress);

}  // namespace popup90
