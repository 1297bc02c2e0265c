// Shared checks of rendered meshes against the analytic solid (e2e and reference tests).
#pragma once
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>

#include "popup90/base/files.hpp"
#include "popup90/geom/mesh.hpp"
#include "popup90/model/constraints.hpp"
#include "popup90/model/design_json.hpp"
#include "popup90/pipeline/pipeline.hpp"
#include "popup90/scad/openscad_runner.hpp"

namespace popup90::test {

struct Cmd {
  int rc;
  std::string out;
};

inline Cmd run(const std::string& cmd) {
  const std::string log = "e2e_cmd.log";
  const int st = std::system((cmd + " > " + log + " 2>&1").c_str());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, read_text_file(log)};
}

// `popup90 generate ARGS -o FOLDER` into a fresh folder (relative to the working directory).
inline std::filesystem::path generate_into(const std::string& folder, const std::string& args) {
  const std::filesystem::path out = std::filesystem::absolute(folder);
  std::filesystem::remove_all(out);
  const Cmd c = run(std::string(POPUP90_BIN) + " generate " + args + " -o " + out.string());
  INFO(c.out);
  REQUIRE(c.rc == 0);
  return out;
}

inline std::string example(const std::string& name) {
  return std::string(POPUP90_SOURCE_DIR) + "/examples/" + name + "/" + name + ".popup.json";
}

// Runs openscad on a generated file the way a maker would, with -D definitions.
inline Mesh openscad_render(const std::string& scad, const std::string& stl, const std::vector<std::string>& defs) {
  std::vector<std::string> args{"-o", stl, "--export-format", "binstl"};
  for (const auto& d : defs) args.insert(args.end(), {"-D", d});
  args.push_back(scad);
  const OpenscadRun r = run_openscad(find_openscad(""), args);
  INFO(r.log);
  REQUIRE(r.exit_code == 0);
  for (const auto& p : r.problems) FAIL_CHECK("openscad: " << p);
  return read_stl(stl);
}

inline double measured_thickness(const Mesh& m, double x, double y, double* top) {
  double t = 0;
  *top = -1e9;
  for (auto [z0, z1] : z_intervals(m, x, y)) t += z1 - z0, *top = std::max(*top, z1);
  return t;
}

inline double expected_thickness(const csg::Program& prog, const PrintParams& p, double x, double y) {
  double t = 0;
  for (const auto& s : prog.patches) t += csg::analytic_thickness(csg::planar_body(s.body).value(), p, x, y);
  return t;
}

// The mesh's thickness field equals the analytic one on a grid (away from discontinuities).
inline void check_thickness_field(const Mesh& m, const Prepared& prep, const PrintParams& p) {
  const Rect c = prep.kin.card();
  int probed = 0;
  for (double x = c.x0 + 0.1234; x < c.x1; x += 0.937)
    for (double y = c.y0 + 0.0789; y < c.y1; y += 0.913) {
      const double e = expected_thickness(prep.program, p, x, y);
      bool smooth = true;
      for (double dx : {-0.06, 0.06})
        for (double dy : {-0.06, 0.06})
          smooth &= std::abs(expected_thickness(prep.program, p, x + dx, y + dy) - e) < 1e-12;
      if (!smooth) continue;
      double top;
      const double got = measured_thickness(m, x, y, &top);
      INFO("at x = " << x << ", y = " << y);
      CHECK(got == doctest::Approx(e).epsilon(1e-4));
      if (e > 0) CHECK(top == doctest::Approx(p.T).epsilon(1e-5));
      ++probed;
    }
  CHECK(probed > 1000);
}

// Every hinge web is exactly T_f thick at the top surface; the slab beside it is T.
inline void check_hinges(const Mesh& m, const Prepared& prep, const PrintParams& p) {
  auto web = [&](double x, double y, const char* what) {
    double top;
    const double t = measured_thickness(m, x, y, &top);
    INFO(what << " at x = " << x << ", y = " << y);
    CHECK(t == doctest::Approx(p.T_f).epsilon(1e-4));
    CHECK(top == doctest::Approx(p.T).epsilon(1e-5));
  };
  auto longest = [](const std::vector<HingePiece>& v) {
    REQUIRE(!v.empty());
    return *std::max_element(v.begin(), v.end(), [](auto& a, auto& b) { return a.x1 - a.x0 < b.x1 - b.x0; });
  };
  const auto base_piece = longest(hinge_pieces(prep.kin, p, 0, PatchKind::vertical));
  web((base_piece.x0 + base_piece.x1) / 2, p.g_f / 4, "base fold web (wall side)");
  web((base_piece.x0 + base_piece.x1) / 2, -p.g_f / 4, "base fold web (floor side)");
  for (const auto& g : prep.kin.components()) {
    if (g.id == 0) continue;
    const auto pv = longest(hinge_pieces(prep.kin, p, g.id, PatchKind::vertical));
    const auto ph = longest(hinge_pieces(prep.kin, p, g.id, PatchKind::horizontal));
    web((pv.x0 + pv.x1) / 2, g.Y_V + p.g_f / 2, "concave web of V");
    web((ph.x0 + ph.x1) / 2, g.Y_H - p.g_f / 2, "concave web of H");
    web((g.x0 + g.x1) / 2, g.Y_C - p.g_f / 4, "convex web, V side");
    web((g.x0 + g.x1) / 2, g.Y_C + p.g_f / 4, "convex web, H side");
    double top;
    CHECK(measured_thickness(m, (pv.x0 + pv.x1) / 2, g.Y_V + p.g_f + 0.3, &top) == doctest::Approx(p.T).epsilon(1e-4));
  }
}

// The shell block that follows the tutorial marker in README.md.
inline std::string tutorial_script() {
  const std::string readme = read_text_file(std::string(POPUP90_SOURCE_DIR) + "/README.md");
  const auto mark = readme.find("<!-- tutorial:");
  REQUIRE(mark != std::string::npos);
  const auto start = readme.find("```sh\n", mark);
  REQUIRE(start != std::string::npos);
  const auto end = readme.find("\n```", start + 6);
  REQUIRE(end != std::string::npos);
  return readme.substr(start + 6, end - start - 6) + "\n";
}

// A scratch folder that looks like the repository to the README's commands.
inline std::filesystem::path scratch(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::absolute(name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::filesystem::create_directory_symlink(std::filesystem::path(POPUP90_SOURCE_DIR) / "examples", dir / "examples");
  std::filesystem::create_directory_symlink(std::filesystem::path(POPUP90_BIN).parent_path().parent_path(),
                                            dir / "build");
  return dir;
}

// The authors' bunny layout as a design in FOLDER ("": their data is not in ../shared).
inline std::string reference_bunny(const std::string& folder) {
  const std::string shared = POPUP90_SHARED_DIR;
  const std::string layout = shared + "/data/reference/bunny_layout.txt";
  if (!std::filesystem::exists(layout)) return "";
  const std::filesystem::path out = std::filesystem::absolute(folder);
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  const std::string design = (out / "bunny.popup.json").string();
  const Cmd imp = run(std::string(POPUP90_BIN) + " import-layout " + layout +
                      " --base 100,73.483635,44.757919 --scale 10 --up y --target " + shared +
                      "/data/reference/bunny.stl -o " + design);
  INFO(imp.out);
  REQUIRE(imp.rc == 0);
  return design;
}

}  // namespace popup90::test
