#include <doctest/doctest.h>

#include <zip.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "helpers.hpp"
#include "popup90/base/error.hpp"
#include "popup90/model/target_mesh.hpp"

using namespace popup90;

namespace {

// A design whose target is `file` (written by the test in the working directory).
Design with_target(const std::string& file, double scale = 1, const std::string& up = "z",
                   std::array<double, 3> tr = {0, 0, 0}) {
  Design d = test::make_design({100, 70, 50}, {});
  d.source_path = "t.popup.json";
  d.target = Target{file, scale, up, tr};
  return d;
}

std::string error_of(const Design& d) {
  try {
    load_target(d);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// A tetrahedron, outward, optionally without its last face or inside out.
std::string tetra(bool drop_face = false, bool inside_out = false, double dx = 0) {
  std::string s = "OFF\n4 " + std::string(drop_face ? "3" : "4") + " 0\n";
  for (auto p : {std::array<double, 3>{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}})
    s += std::to_string(p[0] + dx) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (int i = 0; i < (drop_face ? 3 : 4); ++i)
    s += inside_out
             ? "3 " + std::to_string(f[i][0]) + " " + std::to_string(f[i][2]) + " " + std::to_string(f[i][1]) + "\n"
             : "3 " + std::to_string(f[i][0]) + " " + std::to_string(f[i][1]) + " " + std::to_string(f[i][2]) + "\n";
  return s;
}

}  // namespace

TEST_SUITE("target") {
  TEST_CASE("a closed mesh is read, scaled, turned y-up and moved") {
    write("tetra.off", tetra());
    TargetInfo info;
    const Mesh m = load_target(with_target("tetra.off", 2, "y", {1, 2, 3}), &info);
    CHECK(info.triangles == 4);
    CHECK(info.volume == doctest::Approx(8 * 1000.0 / 6));
    // (x, y, z) -> (x, -z, y) * 2 + (1, 2, 3): the apex (0, 0, 10) goes to y = -20 + 2.
    CHECK(info.bbox.min.y == doctest::Approx(-18));
    CHECK(info.bbox.max.z == doctest::Approx(23));
    CHECK(info.bbox.max.x == doctest::Approx(21));
    CHECK(info.repairs.empty());
    CHECK(m.vertices.size() == 4);
  }

  TEST_CASE("placement: signed up axes, and target.rotate about the mesh's centre before them") {
    write("tetra.off", tetra(false));  // (0,0,0), (10,0,0), (0,10,0), (0,0,10)
    auto placed = [](const std::string& up, std::array<double, 3> rot = {0, 0, 0}) {
      Design d = with_target("tetra.off", 1, up);
      d.target->rotate = rot;
      return load_target(d);
    };
    auto has = [](const Mesh& m, Vec3 p) {
      return std::any_of(m.vertices.begin(), m.vertices.end(),
                         [&](const Vec3& v) { return glm::length(v - p) < 1e-5; });
    };
    // Each up axis goes to +z by a rotation (no mirror: the volume keeps its sign).
    for (const char* up : {"x", "-x", "y", "-y", "z", "-z"}) {
      CAPTURE(up);
      CHECK(analyze(placed(up)).volume == doctest::Approx(1000.0 / 6));
    }
    CHECK(has(placed("x"), {0, 0, 10}));    // (10, 0, 0) up
    CHECK(has(placed("-x"), {0, 0, -10}));  // (10, 0, 0) down
    CHECK(has(placed("y"), {0, 0, 10}));    // (0, 10, 0) up
    CHECK(has(placed("-y"), {0, 0, -10}));  // (0, 10, 0) down
    CHECK(has(placed("-z"), {0, 0, -10}));  // (0, 0, 10) down
    // 90° about z around the centre (5, 5, 5): (x, y) -> (10 - y, x).
    const Mesh r = placed("z", {0, 0, 90});
    CHECK(has(r, {10, 10, 0}));
    CHECK(has(r, {10, 0, 10}));
    CHECK(analyze(r).volume == doctest::Approx(1000.0 / 6));
    // Rotation first, then up: 90° about x takes (0, 10, 0) to (0, 10, 10); y up then to (0, -10, 10).
    CHECK(has(placed("y", {90, 0, 0}), {0, -10, 10}));
  }

  // 3MF as PrusaSlicer and Printables write it: a zip with a root relationship naming the model
  // part; objects with a mesh or components, build items with transforms, a unit.
  TEST_CASE("3MF targets: every build item, components and transforms, the model's unit") {
    auto write_3mf = [](const std::string& path, const std::string& model_name, const std::string& model) {
      int err = 0;
      zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
      REQUIRE(z);
      const std::string rels =
          "<?xml version=\"1.0\"?><Relationships xmlns=\"http://schemas.openxmlformats.org/package/2006/"
          "relationships\"><Relationship Target=\"/" +
          model_name +
          "\" Id=\"r0\" Type=\"http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel\"/>"
          "</Relationships>";
      // The texts outlive zip_close, which reads them.
      static std::vector<std::string> texts;
      texts = {rels, model};
      const std::string names[] = {"_rels/.rels", model_name};
      for (int i = 0; i < 2; ++i)
        REQUIRE(zip_file_add(z, names[i].c_str(), zip_source_buffer(z, texts[i].data(), texts[i].size(), 0),
                             ZIP_FL_OVERWRITE) >= 0);
      REQUIRE(zip_close(z) == 0);
    };
    // A unit tetrahedron (edges 1 along the axes); the build places it twice: itself moved by
    // (2, 0, 0), and a component of a second object scaled by 2 and moved by (0, 5, 0); in cm.
    const std::string tetra =
        "<mesh><vertices><vertex x=\"0\" y=\"0\" z=\"0\"/><vertex x=\"1\" y=\"0\" z=\"0\"/><vertex x=\"0\" y=\"1\" "
        "z=\"0\"/><vertex x=\"0\" y=\"0\" z=\"1\"/></vertices><triangles><triangle v1=\"0\" v2=\"2\" v3=\"1\"/>"
        "<triangle v1=\"0\" v2=\"1\" v3=\"3\"/><triangle v1=\"0\" v2=\"3\" v3=\"2\"/><triangle v1=\"1\" v2=\"2\" "
        "v3=\"3\"/></triangles></mesh>";
    const std::string model =
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?><model unit=\"centimeter\" "
        "xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\"><resources><object id=\"1\" "
        "type=\"model\">" +
        tetra +
        "</object><object id=\"2\" type=\"model\"><components><component objectid=\"1\" transform=\"2 0 0 0 2 0 0 0 "
        "2 0 5 0\"/></components></object></resources><build><item objectid=\"1\" transform=\"1 0 0 0 1 0 0 0 1 2 "
        "0 0\"/><item objectid=\"2\"/></build></model>";
    write_3mf("two.3mf", "3D/Objects/two.model", model);
    TargetInfo info;
    const Mesh m = read_target(with_target("two.3mf"), &info);
    const MeshReport r = analyze(m);
    CHECK(r.closed_manifold());
    CHECK(r.components == 2);
    // mm: (1/6 + 8/6) cm³ = 1500 mm³; x from 0 (the scaled one) to 30, y from 0 to 70.
    CHECK(r.volume == doctest::Approx(1500));
    CHECK(r.bbox.min.x == doctest::Approx(0));
    CHECK(r.bbox.max.x == doctest::Approx(30));
    CHECK(r.bbox.max.y == doctest::Approx(70));
    CHECK(r.bbox.max.z == doctest::Approx(20));
    // Broken packages say what is wrong.
    write("not.3mf", "plain text");
    CHECK(error_of(with_target("not.3mf")).find("not a 3MF package") != std::string::npos);
    write_3mf("bad.3mf", "3D/3dmodel.model", "<model><resources/><build><item objectid=\"9\"/></build></model>");
    CHECK(error_of(with_target("bad.3mf")).find("names object 9, which is not there") != std::string::npos);
    write_3mf("idx.3mf", "3D/3dmodel.model",
              "<model><resources><object id=\"1\"><mesh><vertices><vertex x=\"0\" y=\"0\" z=\"0\"/></vertices>"
              "<triangles><triangle v1=\"0\" v2=\"1\" v3=\"2\"/></triangles></mesh></object></resources><build>"
              "<item objectid=\"1\"/></build></model>");
    CHECK(error_of(with_target("idx.3mf")).find("names vertex 1 of a mesh of 1") != std::string::npos);
  }

  TEST_CASE("an inside-out mesh is reoriented and the repair reported") {
    write("inverted.off", tetra(false, true));
    TargetInfo info;
    load_target(with_target("inverted.off"), &info);
    REQUIRE(info.repairs.size() == 1);
    CHECK(info.repairs[0].find("inside out") != std::string::npos);
    CHECK(info.volume > 0);
  }

  TEST_CASE("bad targets get errors that say what is wrong and how much") {
    CHECK(error_of(with_target("missing.stl")) == "t.popup.json: target.file: missing.stl: no such file");
    write("empty.stl", "");
    CHECK(error_of(with_target("empty.stl")) == "t.popup.json: target.file: empty.stl: the file is empty");
    write("t.xyz", "1 2 3");
    CHECK(error_of(with_target("t.xyz")).find("unsupported format \".xyz\"") != std::string::npos);
    write("open.off", tetra(true));
    auto no_repair = [](Design d) {
      d.target->repair = false;
      return d;
    };
    CHECK(error_of(no_repair(with_target("open.off"))).find("not closed: 3 boundary edges") != std::string::npos);
    {  // Repaired: the missing face filled, the tetrahedron's volume (10³/6) back.
      TargetInfo info;
      load_target(with_target("open.off"), &info);
      CHECK(info.repair.find("filled 1 hole") == 0);
      CHECK(info.volume == doctest::Approx(1000.0 / 6));
    }
    // Two interpenetrating tetrahedra in one file.
    std::string two = "OFF\n8 8 0\n";
    for (double dx : {0.0, 3.0})
      for (auto p : {std::array<double, 3>{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}})
        two += std::to_string(p[0] + dx) + " " + std::to_string(p[1] + dx / 3) + " " + std::to_string(p[2] + dx / 3) +
               "\n";
    for (int o : {0, 4})
      for (auto f : {std::array<int, 3>{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}})
        two += "3 " + std::to_string(f[0] + o) + " " + std::to_string(f[1] + o) + " " + std::to_string(f[2] + o) + "\n";
    write("crossing.off", two);
    CHECK(error_of(no_repair(with_target("crossing.off"))).find("intersects itself") != std::string::npos);
    {  // Repaired exactly: their union, more than one tetrahedron, less than two (they overlap).
      TargetInfo info;
      const Mesh m = load_target(with_target("crossing.off"), &info);
      CHECK(info.repair == "autorefined (exact)");
      CHECK(info.repair_distance < 1e-9);
      const MeshReport r = analyze(m);
      CHECK(r.closed_manifold());
      CHECK(r.components == 1);
      CHECK(r.volume > 1000.0 / 6 + 1);
      CHECK(r.volume < 2000.0 / 6 - 1);
    }
    write("garbage.stl", "solid x\nfacet normal 0 0 0\n outer loop\n vertex 1 2\nendsolid\n");
    CHECK(!error_of(with_target("garbage.stl")).empty());
  }
}
