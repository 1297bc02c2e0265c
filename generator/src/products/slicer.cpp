#include "popup90/products/slicer.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>

#include <unistd.h>

#include "popup90/base/cleanup.hpp"
#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"
#include "popup90/base/process.hpp"
#include "resources.hpp"

namespace popup90 {

namespace fs = std::filesystem;

std::string find_prusa_slicer() {
  if (const char* e = std::getenv("POPUP90_PRUSA_SLICER"); e && *e) {
    if (!file_problem(e).empty() || access(e, X_OK) != 0)
      throw Error(std::string("POPUP90_PRUSA_SLICER=") + e +
                  ": not an executable file (unset it to use prusa-slicer from PATH)");
    return e;
  }
  return search_path("prusa-slicer");
}

namespace {
std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}
// Lines that report trouble; its trace and progress lines do not count.
std::vector<std::string> problems_in(const std::string& log) {
  std::vector<std::string> out;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    const std::string l = lower(line);
    if (l.find("[trace]") != std::string::npos || l.find("[info]") != std::string::npos) continue;
    if (l.find("error") != std::string::npos || l.find("warning") != std::string::npos ||
        l.find("repair") != std::string::npos || l.find("fail") != std::string::npos)
      out.push_back(line);
  }
  return out;
}
}  // namespace

namespace {
// An estimate line at the end of the G-code; Error naming it when it is missing or not a number.
std::string estimate(const std::string& g, const std::string& gcode, const char* what, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(g, m, std::regex(pattern)))
    throw Error(gcode + ": prusa-slicer wrote no \"" + what +
                "\" estimate: its G-code is incomplete or not PrusaSlicer's");
  return m[1];
}
double number_in(const std::string& text, const std::string& gcode, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !std::isfinite(v) || v < 0)
    throw Error(gcode + ": prusa-slicer's \"" + what + "\" estimate is not a number: " + text.substr(0, 40));
  return v;
}
}  // namespace

SliceRun slice_with_prusa(const std::string& stl, const std::string& gcode, double timeout) {
  const std::string exe = find_prusa_slicer();
  if (exe.empty())
    throw Error("prusa-slicer is not installed (Debian: apt install prusa-slicer), or set POPUP90_PRUSA_SLICER");
  SliceRun r;
  const Captured info = capture({exe, "--info", stl}, {}, timeout);
  if (info.timed_out) throw Error(stl + ": " + timeout_text("prusa-slicer --info", timeout));
  r.manifold = info.out.find("manifold = yes") != std::string::npos;
  // Beside the G-code: in an output set's private staging folder, so both names are unique.
  const std::string cfg = gcode + ".ini.tmp", tmp = gcode + ".tmp";
  const TrackedPath cfg_file(cfg), tmp_file(tmp);
  write_file_atomic(cfg, resources::kSlicerConfig);
  const Captured c = capture({exe, "--export-gcode", "--load", cfg, "-o", tmp, stl}, {}, timeout);
  r.log = info.out + c.out;
  r.problems = problems_in(r.log);
  if (c.timed_out) throw Error(stl + ": " + timeout_text("prusa-slicer", timeout));
  if (c.status != 0 || !fs::exists(tmp))
    throw Error(stl + ": prusa-slicer failed (exit " + std::to_string(c.status) + "):\n" + c.out.substr(0, 4000));
  std::string g = read_text_file(tmp);
  if (g.find("\nG1 ") == std::string::npos && g.compare(0, 3, "G1 ") != 0)
    throw Error(gcode + ": prusa-slicer wrote G-code without a single move (" + std::to_string(g.size()) + " bytes)");
  if (g.size() > 200000) g = g.substr(g.size() - 200000);  // std::regex is slow on megabytes
  r.estimate.time =
      estimate(g, gcode, "estimated printing time", "; estimated printing time \\(normal mode\\) = ([^\\n]+)");
  r.estimate.filament_mm = number_in(estimate(g, gcode, "filament used [mm]", "; filament used \\[mm\\] = ([^\\n]*)"),
                                     gcode, "filament used [mm]");
  r.estimate.filament_g = number_in(estimate(g, gcode, "filament used [g]", "; filament used \\[g\\] = ([^\\n]*)"),
                                    gcode, "filament used [g]");
  std::error_code ec;
  fs::rename(tmp, gcode, ec);
  if (ec) throw Error(gcode + ": cannot write: " + ec.message());
  const Captured v = capture({exe, "--help"}, {}, kProbeTimeout);
  std::smatch vm;
  r.estimate.slicer =
      std::regex_search(v.out, vm, std::regex("PrusaSlicer-([0-9.]+)")) ? "PrusaSlicer " + vm[1].str() : "PrusaSlicer";
  r.estimate.gcode = gcode;
  return r;
}

}  // namespace popup90
