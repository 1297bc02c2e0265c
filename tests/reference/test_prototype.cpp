// Checks against the paper's prototype data in ../shared (never committed to this repository).
// Exits 77 (ctest: skipped) with a clear message when the data is absent.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "../e2e/checks.hpp"
#include "popup90/base/files.hpp"
#include "popup90/model/constraints.hpp"
#include "popup90/model/kinematics.hpp"
#include "popup90/model/prototype_layout.hpp"

using namespace popup90;

namespace {

std::string shared_dir() {
  const char* env = std::getenv("POPUP90_SHARED");
  return env ? env : POPUP90_SHARED_DIR;
}
std::string layout_path() { return shared_dir() + "/data/reference/bunny_layout.txt"; }

Design bunny() { return import_prototype_layout(layout_path(), {100, 73.483635, 44.757919}, 10); }

// prototype-analysis.md §1.7, prototype frame (mm): id, x0, x1, a, b, V fold org, H fold org,
// convex (y, z), flat z of H fold / convex / V fold.
struct Row {
  int id;
  double x0, x1, a, b;
  double vo[3], ho[3];
  double cy, cz;
  double zH, zC, zV;
};
// One row per component, as in the analysis.
// clang-format off
const Row kTable[] = {
    {1, 10.000, 39.492, 58.154, 14.559, {10, 0, 14.559}, {10, 58.154, 0}, 58.154, 14.559, -58.154, -43.596, 14.559},
    {3, 40.309, 47.017, 39.052, 21.451, {40.309, 0, 21.451}, {40.309, 39.052, 0}, 39.052, 21.451, -39.052, -17.600, 21.451},
    {4, 47.663, 64.786, 37.081, 24.000, {47.663, 0, 24.000}, {47.663, 37.081, 0}, 37.081, 24.000, -37.081, -13.081, 24.000},
    {6, 65.415, 88.701, 37.461, 14.187, {65.415, 0, 14.187}, {65.415, 37.461, 0}, 37.461, 14.187, -37.461, -23.274, 14.187},
    {2, 31.258, 50.775, 3.937, 8.306, {31.258, 58.154, 8.306}, {31.258, 62.091, 0}, 62.091, 8.306, -62.091, -53.785, -49.848},
    {5, 52.043, 64.786, 30.871, 3.873, {52.043, 0, 27.873}, {52.043, 30.871, 24.000}, 30.871, 27.873, -6.871, -2.998, 27.873},
    {7, 65.409, 69.755, 35.349, 9.401, {65.409, 0, 23.588}, {65.409, 35.349, 14.187}, 35.349, 23.588, -21.162, -11.761, 23.588},
};
// clang-format on

// SPEC §1: (x, y, z)_proto -> (x, -z, y).
Vec3 from_proto(const double p[3]) { return {p[0], -p[2], p[1]}; }

constexpr double kTol = 1e-3 + 5e-4;  // the table is rounded to 3 decimals

// Imports the bunny layout into a fresh folder with popup90 import-layout; returns the design path.
std::string import_bunny(const std::string& folder, const std::string& extra) {
  namespace fs = std::filesystem;
  const fs::path out = fs::absolute(folder);
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string design = (out / "bunny.popup.json").string();
  const test::Cmd imp = test::run(std::string(POPUP90_BIN) + " import-layout " + layout_path() +
                                  " --base 100,73.483635,44.757919 --scale 10 " + extra + " -o " + design);
  INFO(imp.out);
  REQUIRE(imp.rc == 0);
  return design;
}

}  // namespace

TEST_CASE("bunny layout import reproduces every number of prototype-analysis table 1.7") {
  const Design d = bunny();
  REQUIRE(d.components.size() == 7);
  const Kinematics k(d);
  for (const Row& r : kTable) {
    CAPTURE(r.id);
    const auto& g = k.component(r.id);
    CHECK(std::abs(g.x0 - r.x0) < kTol);
    CHECK(std::abs(g.x1 - r.x1) < kTol);
    CHECK(std::abs(g.a - r.a) < kTol);
    CHECK(std::abs(g.b - r.b) < kTol);
    const Vec3 vo = from_proto(r.vo), ho = from_proto(r.ho);
    for (int i = 0; i < 3; ++i) {
      CHECK(std::abs(g.vfold.origin[i] - vo[i]) < kTol);
      CHECK(std::abs(g.hfold.origin[i] - ho[i]) < kTol);
    }
    // Convex fold (y, z)_proto -> our (y, z) = (-z_proto, y_proto).
    const auto V = k.rect90({r.id, PatchKind::vertical});
    CHECK(std::abs(V[3].y - -r.cz) < kTol);
    CHECK(std::abs(V[3].z - r.cy) < kTol);
    // Flat positions: proto z -> our y' = -z.
    CHECK(std::abs(g.Y_H - -r.zH) < kTol);
    CHECK(std::abs(g.Y_C - -r.zC) < kTol);
    CHECK(std::abs(g.Y_V - -r.zV) < kTol);
  }
}

TEST_CASE("the bunny layout passes every constraint") {
  const Design d = bunny();
  const auto v = check_constraints(d, Kinematics(d));
  for (const auto& x : v) MESSAGE(x.str());
  CHECK(v.empty());
}

TEST_CASE("a layout whose last line has no newline still yields every component") {
  const std::string tmp = "layout_no_newline.txt";
  std::FILE* in = std::fopen(layout_path().c_str(), "rb");
  REQUIRE(in);
  std::string text;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, in)) > 0;) text.append(buf, n);
  std::fclose(in);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  std::FILE* out = std::fopen(tmp.c_str(), "wb");
  std::fwrite(text.data(), 1, text.size(), out);
  std::fclose(out);
  const Design d = import_prototype_layout(tmp, {100, 73.483635, 44.757919}, 10);
  std::remove(tmp.c_str());
  CHECK(d.components.size() == 7);
  CHECK(d.components.back().id == 7);
}

TEST_CASE("the imported bunny layout renders as a planar pop-up: one closed manifold matching the analytic solid") {
  namespace fs = std::filesystem;
  const std::string design = import_bunny("reference_out", "");
  const fs::path out = fs::path(design).parent_path();
  const test::Cmd ren =
      test::run(std::string(POPUP90_BIN) + " render " + design + " -o " + (out / "bunny.stl").string());
  INFO(ren.out);
  REQUIRE(ren.rc == 0);
  const Prepared prep = prepare(design);
  const Mesh m = read_stl((out / "bunny.stl").string());
  const MeshReport r = analyze(m);
  CHECK(r.closed_manifold());
  CHECK(r.components == 1);
  const double analytic = csg::analytic_volume(prep.program, prep.design.print);
  CHECK(std::abs(r.volume - analytic) / analytic < 1e-3);
  CHECK(r.bbox.max.y == doctest::Approx(73.483635).epsilon(1e-6));
  test::check_thickness_field(m, prep, prep.design.print);
  test::check_hinges(m, prep, prep.design.print);
}

TEST_CASE("the prototype's bunny, reproduced: voxel IoU with fabricatable_bunny.stl, one manifold, engines agree") {
  namespace fs = std::filesystem;
  const std::string design =
      import_bunny("reference_bunny", "--up y --target " + shared_dir() + "/data/reference/bunny.stl");
  const fs::path out = fs::path(design).parent_path();
  auto render = [&](const std::string& engine) {
    const std::string stl = (out / engine / "bunny.stl").string();
    const test::Cmd r =
        test::run(std::string(POPUP90_BIN) + " render " + design + " --engine " + engine + " -o " + stl);
    INFO(r.out);
    REQUIRE(r.rc == 0);
    MESSAGE(r.out.substr(r.out.rfind("wrote")));
    return read_stl(stl);
  };
  const Mesh ours = render("native");
  const MeshReport r = analyze(ours);
  CHECK(r.closed_manifold());
  CHECK(r.components == 1);
  // The report's figures for the authors' layout: their Table 1 row (print 21.240 mm, ratio 0.283
  // of their 75.154 mm model; ours is the target's height inside the base box) and the front
  // surface coverage issue 16 measured for it (0.96).
  {
    const auto rep = nlohmann::json::parse(read_text_file((out / "native" / "bunny.report.json").string()));
    CHECK(rep["table1"]["print_height_mm"].get<double>() == doctest::Approx(21.240).epsilon(0.001));
    CHECK(rep["table1"]["ratio"].get<double>() == doctest::Approx(0.283).epsilon(0.05));
    CHECK(rep["coverage"]["surface"]["front"].get<double>() >= 0.95);
  }
  // Golden figures (tests/golden/prototype_bunny.json; the .scad itself is derived from the
  // prototype's data and stays out of the repository: only its hash is recorded).
  {
    const std::string scad = read_text_file((out / "native" / "bunny.scad").string());
    uint64_t h = 1469598103934665603ull;
    for (unsigned char c : scad) h = (h ^ c) * 1099511628211ull;
    char hash[17];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(h));
    const nlohmann::json got = {
        {"volume", r.volume},
        {"triangles", r.triangles},
        {"bbox", {r.bbox.min.x, r.bbox.min.y, r.bbox.min.z, r.bbox.max.x, r.bbox.max.y, r.bbox.max.z}},
        {"scad_fnv1a", hash}};
    const std::string golden = std::string(POPUP90_SOURCE_DIR) + "/tests/golden/prototype_bunny.json";
    if (std::getenv("POPUP90_RECORD_GOLDEN")) {
      write_file_atomic(golden, got.dump(1) + "\n");
    } else {
      const auto want = nlohmann::json::parse(read_text_file(golden));
      CHECK(r.volume == doctest::Approx(want["volume"].get<double>()).epsilon(1e-6));
      CHECK(got["triangles"] == want["triangles"]);
      for (size_t i = 0; i < 6; ++i)
        CHECK(got["bbox"][i].get<double>() == doctest::Approx(want["bbox"][i].get<double>()).epsilon(1e-9));
      CHECK_MESSAGE(got["scad_fnv1a"] == want["scad_fnv1a"], "the generated .scad of the prototype's bunny changed");
    }
  }
  // The prototype's print, Y up with the bed at y = -T: (x, y, z) -> (x, -z, y + T).
  Mesh proto = read_stl(shared_dir() + "/data/reference/fabricatable_bunny.stl");
  for (auto& v : proto.vertices) v = Vec3(v.x, -v.z, v.y + 2.0);
  const MeshReport rp = analyze(proto);
  MESSAGE("prototype: " << rp.summary());
  for (int i = 0; i < 3; ++i) {
    CHECK(std::abs(r.bbox.min[i] - rp.bbox.min[i]) < 0.1);
    CHECK(std::abs(r.bbox.max[i] - rp.bbox.max[i]) < 0.1);
  }
  const VoxelCompare v = voxel_compare(ours, proto, 0.25);
  MESSAGE("voxel IoU with the prototype at 0.25 mm: " << v.iou << " (ours " << v.a << ", prototype " << v.b << ", both "
                                                      << v.both << " voxels); volumes " << r.volume << " vs "
                                                      << rp.volume);
  CHECK(v.iou >= 0.95);
  const Mesh os = render("openscad");
  const VoxelCompare e = voxel_compare(ours, os, 0.25);
  MESSAGE("voxel IoU native vs openscad: " << e.iou);
  CHECK(e.iou >= 0.99);
  CHECK(analyze(os).closed_manifold());
  CHECK(analyze(os).components == 1);
}

int main(int argc, char** argv) {
  if (!std::filesystem::exists(layout_path())) {
    std::printf(
        "SKIPPED: the prototype's reference data is not at %s (it lives in ../shared beside the repository and "
        "is never committed; set POPUP90_SHARED to its folder)\n",
        layout_path().c_str());
    return 77;
  }
  doctest::Context ctx(argc, argv);
  return ctx.run();
}
