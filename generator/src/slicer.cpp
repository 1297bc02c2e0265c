#include "popup90/slicer.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>

#include "popup90/error.hpp"
#include "popup90/files.hpp"
#include "popup90/process.hpp"
#include "resources.hpp"

namespace popup90 {

namespace fs = std::filesystem;

std::string find_prusa_slicer() {
  if (const char* e = std::getenv("POPUP90_PRUSA_SLICER"); e && *e) return e;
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
    if (l.find("error") != std::string::npos || l.find("warning") != std::string::npos || l.find("repair") != std::string::npos ||
        l.find("fail") != std::string::npos)
      out.push_back(line);
  }
  return out;
}
}  // namespace

SliceRun slice_with_prusa(const std::string& stl, const std::string& gcode) {
  const std::string exe = find_prusa_slicer();
  if (exe.empty()) throw Error("prusa-slicer is not installed (Debian: apt install prusa-slicer), or set POPUP90_PRUSA_SLICER");
  SliceRun r;
  const Captured info = capture({exe, "--info", stl});
  r.manifold = info.out.find("manifold = yes") != std::string::npos;
  const std::string cfg = gcode + ".ini.tmp", tmp = gcode + ".tmp";
  write_file_atomic(cfg, resources::kSlicerConfig);
  const Captured c = capture({exe, "--export-gcode", "--load", cfg, "-o", tmp, stl});
  std::error_code ec;
  fs::remove(cfg, ec);
  r.log = info.out + c.out;
  r.problems = problems_in(r.log);
  if (c.status != 0 || !fs::exists(tmp)) {
    fs::remove(tmp, ec);
    throw Error(stl + ": prusa-slicer failed (exit " + std::to_string(c.status) + "):\n" + c.out);
  }
  fs::rename(tmp, gcode);
  // Estimates are comments at the end of the G-code.
  std::string g = read_text_file(gcode);
  if (g.size() > 200000) g = g.substr(g.size() - 200000);  // std::regex is slow on megabytes
  std::smatch m;
  if (std::regex_search(g, m, std::regex("; estimated printing time \\(normal mode\\) = ([^\\n]+)"))) r.estimate.time = m[1];
  if (std::regex_search(g, m, std::regex("; filament used \\[mm\\] = ([0-9.]+)"))) r.estimate.filament_mm = std::stod(m[1]);
  if (std::regex_search(g, m, std::regex("; filament used \\[g\\] = ([0-9.]+)"))) r.estimate.filament_g = std::stod(m[1]);
  const Captured v = capture({exe, "--help"});
  std::smatch vm;
  r.estimate.slicer = std::regex_search(v.out, vm, std::regex("PrusaSlicer-([0-9.]+)")) ? "PrusaSlicer " + vm[1].str() : "PrusaSlicer";
  r.estimate.gcode = gcode;
  return r;
}

}  // namespace popup90
