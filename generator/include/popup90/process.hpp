// Child processes (openscad, node, prusa-slicer): run with stdout and stderr captured.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace popup90 {

struct Captured {
  int status = -1;      // exit code, or 128 + signal
  std::string out;      // stdout + stderr, interleaved as written
  double seconds = 0;
};

// fork/exec of argv (argv[0] a path) with stdout+stderr on one pipe; `on_tick` sees the output
// so far about four times a second (for progress lines).
Captured capture(const std::vector<std::string>& argv, const std::function<void(const Captured&)>& on_tick = {});

// The executable `exe` on PATH, or "".
std::string search_path(const std::string& exe);

}  // namespace popup90
