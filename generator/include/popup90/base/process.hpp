// Child processes (openscad, node, prusa-slicer): run with stdout and stderr captured, in their own
// process group, never outliving popup90, never waited for beyond a timeout.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace popup90 {

struct Captured {
  int status = -1;  // exit code, or 128 + signal
  std::string out;  // stdout + stderr, interleaved as written (the last 16 MiB)
  double seconds = 0;
  bool timed_out = false;  // stopped after the timeout (status then says how it ended)
};

// Seconds an external tool may run before popup90 stops it: `--timeout` of render and calibrate.
constexpr double kDefaultToolTimeout = 1800;
// Asking a tool its version or help takes a moment; a tool that hangs there is not the tool.
constexpr double kProbeTimeout = 60;

// fork/exec of argv (argv[0] a path) with stdout+stderr on one pipe. The child runs in a process
// group of its own, dies with popup90 (PR_SET_PDEATHSIG), is stopped with its group when popup90
// is interrupted (cleanup.hpp), and after `timeout` seconds (0: none: SIGTERM, SIGKILL 2 s later).
// The result is taken when the child exits, not when the pipe closes: what it left running in its
// group (holding the pipe) is killed. `on_tick` sees the output so far about four times a second.
Captured capture(const std::vector<std::string>& argv, const std::function<void(const Captured&)>& on_tick = {},
                 double timeout = kDefaultToolTimeout);

// The executable `exe` on PATH, or "".
std::string search_path(const std::string& exe);

// "prusa-slicer did not finish within 1800 s (--timeout) and was stopped" style wording.
std::string timeout_text(const std::string& tool, double timeout);

}  // namespace popup90
