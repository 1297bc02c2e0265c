// Limits (issue 6): a 500-component design is handled; a 1M-triangle target is refused with a
// clear message before any geometry is built. (Their memory is measured by bench/run.py.)
#include <nlohmann/json.hpp>

#include "checks.hpp"

using namespace popup90;
using namespace popup90::test;
namespace fs = std::filesystem;

namespace {
// 500 components side by side on a 5 m base, each with a small step on its vertical fold.
std::string design_500() {
  nlohmann::ordered_json d;
  d["format"] = "popup90/1";
  d["name"] = "many";
  d["base"] = {{"width", 2510}, {"height", 40}, {"depth", 30}};
  d["print"] = {{"bed", {2600, 200, 250}}};
  auto& cs = d["components"];
  for (int i = 0; i < 250; ++i) {
    cs.push_back({{"id", 2 * i + 1},
                  {"parent", 0},
                  {"fold", "base"},
                  {"x", 5 + 10 * i},
                  {"width", 6},
                  {"height", 20},
                  {"depth", 15}});
    cs.push_back({{"id", 2 * i + 2},
                  {"parent", 2 * i + 1},
                  {"fold", "vertical"},
                  {"x", 1},
                  {"width", 4},
                  {"height", 6},
                  {"depth", 4}});
  }
  return d.dump(1);
}
}  // namespace

TEST_CASE("limits: 500 components are generated and rendered") {
  write_file_atomic("many.popup.json", design_500());
  const Cmd chk = run(std::string(POPUP90_BIN) + " check many.popup.json");
  INFO(chk.out);
  REQUIRE(chk.rc == 0);
  CHECK(chk.out.find("500 components, all constraints hold") != std::string::npos);
  fs::remove_all("many_out");
  const Cmd r = run(std::string(POPUP90_BIN) + " render many.popup.json --engine native -q -o many_out/many.stl");
  INFO(r.out);
  REQUIRE(r.rc == 0);
  const MeshReport m = analyze(read_stl("many_out/many.stl"));
  CHECK(m.closed_manifold());
  CHECK(m.components == 1);
  CHECK(m.bbox.max.x - m.bbox.min.x == doctest::Approx(2510));
}

TEST_CASE("limits: a target of a million triangles is refused with its count and what to do") {
  // Binary STL: a million tiny triangles (only their number matters).
  std::string stl(80, ' ');
  const uint32_t n = 1000000;
  stl.append(reinterpret_cast<const char*>(&n), 4);
  std::string tri(50, '\0');
  for (uint32_t i = 0; i < n; ++i) {
    const float v[12] = {0,
                         0,
                         0,
                         float(i % 1000) * 0.1f,
                         float(i / 1000) * 0.1f,
                         1,
                         float(i % 1000) * 0.1f + 0.05f,
                         float(i / 1000) * 0.1f,
                         1,
                         float(i % 1000) * 0.1f,
                         float(i / 1000) * 0.1f + 0.05f,
                         1};
    std::memcpy(tri.data(), v, 48);
    stl += tri;
  }
  write_file_atomic("million.stl", stl);
  write_file_atomic("million.popup.json",
                    R"({"format": "popup90/1", "name": "million", "base": {"width": 100, "height": 70, "depth": 50},
    "target": {"file": "million.stl"}, "components": []})");
  fs::remove_all("million_out");
  const Cmd r = run(std::string(POPUP90_BIN) + " generate million.popup.json -o million_out");
  INFO(r.out);
  CHECK(r.rc == 2);
  CHECK(r.out.find("the mesh has 1000000 faces, more than popup90's limit of 300000") != std::string::npos);
  CHECK(!fs::exists("million_out"));
}
