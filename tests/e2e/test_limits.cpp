// Limits (issue 6, issue 15 item 4): a 500-component design is handled; a target of a million
// triangles is simplified and renders to a closed manifold print, one of more is refused with a
// clear message before any geometry is built. (Their time and memory: bench/run.py.)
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

// A torus 90 mm across (radii 30 and 15 mm) with ripples 0.03 mm high and 2 mm apart, as a scan
// shows a surface: 2 u v triangles, u = 2 v (bench/fine_meshes.py makes the same one).
void write_rippled_torus(const std::string& path, uint32_t v) {
  const uint32_t u = 2 * v;
  std::vector<Vec3> p;
  for (uint32_t i = 0; i < u; ++i)
    for (uint32_t j = 0; j < v; ++j) {
      const double a = 2 * M_PI * i / u, b = 2 * M_PI * j / v;
      const double r = 15 + 0.03 * std::sin(47 * a) * std::sin(23 * b);
      p.emplace_back((30 + r * std::cos(b)) * std::cos(a), (30 + r * std::cos(b)) * std::sin(a), r * std::sin(b));
    }
  Mesh m;
  m.vertices = p;
  for (uint32_t i = 0; i < u; ++i)
    for (uint32_t j = 0; j < v; ++j) {
      const uint32_t a = i * v + j, b = ((i + 1) % u) * v + j, c = i * v + (j + 1) % v,
                     d = ((i + 1) % u) * v + (j + 1) % v;
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
    }
  write_stl_binary(path, m);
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

namespace {
// A rippled torus of 4 n² triangles through init --size 90, one add --on base and a native render:
// simplified to 90k-100k triangles, the surface moved 0 < d <= 0.05 mm, one closed manifold piece
// on the bed, and the report says so.
void fine_target(int n) {
  write_rippled_torus("fine.stl", n);
  const std::string count = std::to_string(4 * n * n);
  REQUIRE(std::to_string(analyze(read_stl("fine.stl")).triangles) == count);
  fs::remove("fine.popup.json");
  const Cmd init = run(std::string(POPUP90_BIN) + " init --target fine.stl --size 90 -o fine.popup.json");
  INFO(init.out);
  REQUIRE(init.rc == 0);
  // "simplified from 1000000 to N triangles (...), surface moved at most D mm"
  const std::string said = "simplified from " + count + " to ";
  const auto at = init.out.find(said);
  REQUIRE(at != std::string::npos);
  const size_t kept = std::stoul(init.out.substr(at + said.size()));
  CHECK(kept <= 100000);
  CHECK(kept >= 90000);
  const auto moved = init.out.find("surface moved at most ", at);
  REQUIRE(moved != std::string::npos);
  const double d = std::stod(init.out.substr(moved + 22));
  MESSAGE(count << " triangles simplified to " << kept << ", surface moved at most " << d << " mm");
  CHECK(d <= 0.05);
  CHECK(d > 0);
  const Cmd add = run(std::string(POPUP90_BIN) + " add fine.popup.json --on base");
  INFO(add.out);
  REQUIRE(add.rc == 0);
  fs::remove_all("fine_out");
  const Cmd r = run(std::string(POPUP90_BIN) + " render fine.popup.json -q -o fine_out/fine.stl");
  INFO(r.out);
  REQUIRE(r.rc == 0);
  const MeshReport m = analyze(read_stl("fine_out/fine.stl"));
  CHECK_MESSAGE(m.closed_manifold(), m.summary());
  CHECK(m.components == 1);
  CHECK(std::abs(m.bbox.min.z) < 1e-5);
  CHECK(read_text_file("fine_out/fine.report.md").find(said) != std::string::npos);
}
}  // namespace

// Every run at 300k triangles (simplified, as above 200k); the limit itself, 1M, in the long
// tests (ctest -L long, 80 s; its time and memory are bench/RESULTS.md's fine rows).
TEST_CASE("limits: a target of 300 thousand triangles is simplified and renders") { fine_target(274); }
TEST_CASE("limits (long): a target of a million triangles is simplified and renders") { fine_target(500); }

TEST_CASE("limits: a target of more than a million triangles is refused with its count and what to do") {
  // Binary STL: a million and one tiny triangles (only their number matters).
  std::string stl(80, ' ');
  const uint32_t n = 1000001;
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
  CHECK(r.out.find("the mesh has 1000001 faces, more than popup90's limit of 1000000") != std::string::npos);
  CHECK(!fs::exists("million_out"));
}
