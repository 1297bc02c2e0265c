// popup90 auto on targets whose best layout is known by construction: a box (one component
// carries its whole front), a box on a box set back (the front faces lie further apart than the
// height cap allows one relief: a component on a component), the same lying on its side (the
// orientation is chosen: at least as good as the one given), a sphere and a torus (no one relief
// within the cap: a staircase); what auto keeps of a hand layout (--keep, add --auto). Every design auto writes passes
// check and verify, prints as one closed manifold piece, and reproduces the front faces within the height cap.
#include <doctest/doctest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "checks.hpp"
#include "popup90/model/design_json.hpp"

namespace popup90::test {

namespace {

// A prism along x over a star-shaped polygon in (y, z) (seen from its first point), closed.
Mesh prism_x(const std::vector<std::array<double, 2>>& poly, double x0, double x1) {
  Mesh m;
  const uint32_t n = uint32_t(poly.size());
  for (const double x : {x0, x1})
    for (const auto& p : poly) m.vertices.push_back({x, p[0], p[1]});
  for (uint32_t i = 1; i + 1 < n; ++i) {
    m.triangles.push_back({0, i + 1, i});          // x0 cap, facing -x
    m.triangles.push_back({n, n + i, n + i + 1});  // x1 cap
  }
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t j = (i + 1) % n;
    m.triangles.push_back({i, j, n + j});
    m.triangles.push_back({i, n + j, n + i});
  }
  if (analyze(m).volume < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

// A step: a box 30 deep and 20 high, and on it one 12 deep, 20 higher, flush at the back (up z,
// front -y). Placed with 0.1 of its depth behind the wall (--behind 0.1), both front faces stand
// in front of it, 18 mm apart.
Mesh step_mesh() { return prism_x({{0, 0}, {-30, 0}, {-30, 20}, {-12, 20}, {-12, 40}, {0, 40}}, 0, 40); }

struct Outcome {
  Design design;
  nlohmann::json report;
  std::string log;
};

// auto, then check, verify and a native render with its report.
Outcome auto_and_render(const std::string& mesh_file, const std::string& args) {
  const std::string bin = POPUP90_BIN, design = "auto.popup.json";
  const Cmd a = run(bin + " auto " + mesh_file + " -o " + design + " --force " + args);
  INFO(a.out);
  REQUIRE(a.rc == 0);
  const Cmd c = run(bin + " check " + design);
  CHECK_MESSAGE(c.rc == 0, c.out);
  const Cmd v = run(bin + " verify " + design);
  CHECK_MESSAGE(v.rc == 0, v.out);
  const Cmd r = run(bin + " render " + design + " --engine native -o out/auto.stl --force");
  INFO(r.out);
  REQUIRE(r.rc == 0);
  const MeshReport mr = analyze(read_stl("out/auto.stl"));
  CHECK(mr.closed_manifold());
  CHECK(mr.components == 1);
  return {load_design(design), nlohmann::json::parse(read_text_file("out/auto.report.json")), a.out};
}

// The bound auto prints (no tree covers more of the front at the cap), as a share.
double bound_in(const std::string& log) {
  const size_t at = log.find("cover more than ");
  REQUIRE(at != std::string::npos);
  return std::stod(log.substr(at + 16)) / 100;
}

// A sphere of radius r (UV: n rings, 2n segments) and a torus (radii R, r) whose ring stands in
// the x-z plane, its hole along y: both centred at the origin, closed, outward.
Mesh sphere_mesh(double r, int n) {
  Mesh m;
  const double pi = std::acos(-1.0);
  m.vertices.push_back({0, 0, r});
  for (int i = 1; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double th = pi * i / n, ph = pi * j / n;
      m.vertices.push_back({r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th)});
    }
  m.vertices.push_back({0, 0, -r});
  const uint32_t last = uint32_t(m.vertices.size() - 1);
  auto at = [&](int i, int j) { return uint32_t(1 + (i - 1) * 2 * n + (j % (2 * n))); };
  for (int j = 0; j < 2 * n; ++j) m.triangles.push_back({0, at(1, j), at(1, j + 1)});
  for (int i = 1; i < n - 1; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
      m.triangles.push_back({at(i, j + 1), at(i + 1, j), at(i + 1, j + 1)});
    }
  for (int j = 0; j < 2 * n; ++j) m.triangles.push_back({last, at(n - 1, j + 1), at(n - 1, j)});
  if (analyze(m).volume < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}
Mesh torus_mesh(double R, double r, int nu, int nv) {
  Mesh m;
  const double pi = std::acos(-1.0);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * pi * i / nu, v = 2 * pi * j / nv;
      m.vertices.push_back({(R + r * std::cos(v)) * std::cos(u), r * std::sin(v), (R + r * std::cos(v)) * std::sin(u)});
    }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const uint32_t a = uint32_t(i * nv + j), b = uint32_t(((i + 1) % nu) * nv + j);
      const uint32_t c = uint32_t(i * nv + (j + 1) % nv), d = uint32_t(((i + 1) % nu) * nv + (j + 1) % nv);
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
    }
  if (analyze(m).volume < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

}  // namespace

TEST_CASE("auto: a sphere and a torus facing the front: most of the front within the cap, never past the bound") {
  // Neither fits one relief within the cap (a sphere 40 mm across, 60 % of it in front of the
  // wall: 24 mm deep; the cap leaves 0.35 x 40 - T = 12): a staircase of components carries it.
  write_stl_binary("sphere.stl", sphere_mesh(20, 32));
  const Outcome s = auto_and_render("sphere.stl", "--up z");
  INFO(s.log);
  const double sf = s.report["coverage"]["surface"]["front"];
  CHECK(sf >= 0.9);
  CHECK(double(s.report["table1"]["ratio"]) <= 0.35);
  CHECK(s.design.components.size() >= 2);
  CHECK(bound_in(s.log) >= sf - 0.01);
  CHECK(bound_in(s.log) < 1.0);  // the sphere's top and bottom recede faster than a cap-deep staircase
  write_stl_binary("torus.stl", torus_mesh(20, 7, 64, 24));
  const Outcome t = auto_and_render("torus.stl", "--up z");
  INFO(t.log);
  const double tf = t.report["coverage"]["surface"]["front"];
  CHECK(tf >= 0.9);
  CHECK(double(t.report["table1"]["ratio"]) <= 0.35);
  CHECK(bound_in(t.log) >= tf - 0.01);
}

TEST_CASE("auto: a box against the wall is carried whole by one component") {
  write_stl_binary("box.stl", prism_x({{0, 0}, {-25, 0}, {-25, 30}, {0, 30}}, 0, 40));
  const Outcome o = auto_and_render("box.stl", "--up z");
  CHECK(o.design.components.size() >= 1);
  const double front = o.report["coverage"]["surface"]["front"], ratio = o.report["table1"]["ratio"];
  CHECK(front >= 0.97);
  CHECK(ratio <= 0.35);
  CHECK(bound_in(o.log) >= 0.99);  // one riser behind its front face carries all of it
}

TEST_CASE("auto: a box on a box set back needs a component standing on one") {
  write_stl_binary("step.stl", step_mesh());
  const Outcome o = auto_and_render("step.stl", "--up z --behind 0.1");
  const double front = o.report["coverage"]["surface"]["front"], ratio = o.report["table1"]["ratio"];
  INFO(o.log);
  CHECK(front >= 0.95);
  CHECK(ratio <= 0.35);
  // One relief over both front faces would be 18 mm deep, more than the cap leaves (0.35 of the
  // 39 mm in the base box, less T): the upper face is carried by a component on another's H fold.
  CHECK(std::any_of(o.design.components.begin(), o.design.components.end(),
                    [](const Component& c) { return c.parent != 0 && c.fold == FoldKind::horizontal; }));
  // A tighter cap is kept too.
  const Outcome t = auto_and_render("step.stl", "--up z --behind 0.1 --ratio 0.3");
  CHECK(double(t.report["table1"]["ratio"]) <= 0.3);
}

TEST_CASE("auto: a step on its side: the orientation chosen covers at least as much, the same design every run") {
  // The step turned (a rotation) so its up is the mesh's +x.
  Mesh m = step_mesh();
  for (auto& v : m.vertices) v = Vec3(v.z, v.x, v.y);
  write_stl_binary("side.stl", m);
  const Outcome given = auto_and_render("side.stl", "--behind 0.1 --up z");
  const Outcome o = auto_and_render("side.stl", "--behind 0.1");
  INFO(o.log);
  CHECK(o.log.find("orientation: ") != std::string::npos);
  CHECK(o.log.find("repaired") == std::string::npos);
  const double front = o.report["coverage"]["surface"]["front"], ratio = o.report["table1"]["ratio"];
  CHECK(front >= double(given.report["coverage"]["surface"]["front"]) - 0.01);
  CHECK(front >= 0.9);
  CHECK(ratio <= 0.35);
  const std::string first = read_text_file("auto.popup.json");
  REQUIRE(run(std::string(POPUP90_BIN) + " auto side.stl -o auto.popup.json --force -q --behind 0.1").rc == 0);
  CHECK(read_text_file("auto.popup.json") == first);
}

namespace {
bool same_component(const Component& a, const Component& b) {
  return a.id == b.id && a.parent == b.parent && a.fold == b.fold && a.x == b.x && a.width == b.width &&
         a.height == b.height && a.depth == b.depth;
}
double front_of(const std::string& design) {
  const Cmd r = run(std::string(POPUP90_BIN) + " render " + design + " --engine native -o out/k.stl --force");
  INFO(r.out);
  REQUIRE(r.rc == 0);
  const MeshReport mr = analyze(read_stl("out/k.stl"));
  CHECK(mr.closed_manifold());
  CHECK(mr.components == 1);
  return nlohmann::json::parse(read_text_file("out/k.report.json"))["coverage"]["surface"]["front"];
}
}  // namespace

TEST_CASE("auto: --keep and add --auto lay out around the components the user keeps") {
  const std::string bin = POPUP90_BIN;
  write_stl_binary("hand.stl", step_mesh());
  // A hand component under the lower box's top (z 19 once sunk 1 mm), 2 mm behind its front.
  REQUIRE(run(bin + " init --target hand.stl --up z --behind 0.1 -o hand.popup.json --force").rc == 0);
  REQUIRE(run(bin + " add hand.popup.json --on base --width 36 --height 19 --depth 25").rc == 0);
  const Design hand = load_design("hand.popup.json");
  const double hand_front = front_of("hand.popup.json");
  // add --auto fills the fold named, and nothing else; what was there stays as it was.
  Cmd a = run(bin + " add hand.popup.json --on 1.horizontal --auto");
  INFO(a.out);
  REQUIRE(a.rc == 0);
  const Design added = load_design("hand.popup.json");
  REQUIRE(added.components.size() > 1);
  CHECK(same_component(added.components[0], hand.components[0]));
  for (size_t i = 1; i < added.components.size(); ++i) CHECK(added.components[i].parent != 0);
  CHECK(std::any_of(added.components.begin(), added.components.end(),
                    [](const Component& c) { return c.parent == 1 && c.fold == FoldKind::horizontal; }));
  CHECK(a.out.find(std::to_string(added.components[1].id)) != std::string::npos);  // the new id, for scripts
  CHECK(run(bin + " check hand.popup.json").rc == 0);
  CHECK(run(bin + " verify hand.popup.json").rc == 0);
  CHECK(front_of("hand.popup.json") >= hand_front - 0.005);
  // add --auto chooses the sizes: it refuses them.
  const std::string before = read_text_file("hand.popup.json");
  a = run(bin + " add hand.popup.json --on base --auto --width 10");
  CHECK(a.rc == 2);
  CHECK(read_text_file("hand.popup.json") == before);

  // auto on a design: in place only with --keep (or --force); an unknown id is named.
  a = run(bin + " auto hand.popup.json -q");
  CHECK(a.rc == 2);
  CHECK(a.out.find("--keep") != std::string::npos);
  a = run(bin + " auto hand.popup.json --keep 7 -q");
  CHECK(a.rc == 2);
  CHECK(a.out.find("--keep 7") != std::string::npos);
  CHECK(read_text_file("hand.popup.json") == before);
  // --keep 2 keeps what it stands on too, and lays out the rest around them.
  const int child = added.components[1].id;
  a = run(bin + " auto hand.popup.json --keep " + std::to_string(child) + " -o kept.popup.json --force -q");
  INFO(a.out);
  REQUIRE(a.rc == 0);
  CHECK(read_text_file("hand.popup.json") == before);
  const Design kept = load_design("kept.popup.json");
  for (const int id : {1, child}) {
    const Component* k = kept.find(id);
    REQUIRE(k);
    CHECK(same_component(*k, *added.find(id)));
  }
  CHECK(run(bin + " check kept.popup.json").rc == 0);
  CHECK(run(bin + " verify kept.popup.json").rc == 0);
  CHECK(front_of("kept.popup.json") >= hand_front - 0.005);
}

TEST_CASE("auto: refusals name the file and write nothing") {
  const std::string bin = POPUP90_BIN;
  write_stl_binary("box2.stl", prism_x({{0, 0}, {-25, 0}, {-25, 30}, {0, 30}}, 0, 40));
  write_file_atomic("kept.popup.json", "{}");
  Cmd c = run(bin + " auto box2.stl -o kept.popup.json");
  CHECK(c.rc == 2);
  CHECK(c.out.find("kept.popup.json: exists") != std::string::npos);
  CHECK(read_text_file("kept.popup.json") == "{}");
  c = run(bin + " auto missing.stl -o new.popup.json");
  CHECK(c.rc == 2);
  CHECK(c.out.find("missing.stl") != std::string::npos);
  CHECK(!std::filesystem::exists("new.popup.json"));
}

}  // namespace popup90::test
