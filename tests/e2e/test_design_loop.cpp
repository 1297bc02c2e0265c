// The design loop end to end (issue 7): the README's tutorial, run command by command by the real
// binary, must end in a printable bunny; `watch` must follow edits; refused edits change nothing.
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <sstream>
#include <thread>

#include "checks.hpp"

using namespace popup90;
using namespace popup90::test;
namespace fs = std::filesystem;

namespace {

// Polls `ok` every 25 ms for up to `seconds`; its last answer.
bool wait_for(const std::function<bool()>& ok, double seconds) {
  for (int i = 0; i < seconds * 40 && !ok(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  return ok();
}

const std::string bin = POPUP90_BIN;

}  // namespace

TEST_CASE("design loop: the README tutorial builds a printable bunny from init to STL") {
  if (!fs::exists(fs::path(POPUP90_SOURCE_DIR) / "examples/bunny/bunny.off")) {
    FAIL("examples/bunny/bunny.off is missing: run scripts/make_targets.sh (scripts/test.sh does)");
  }
  const fs::path dir = scratch("tutorial");
  write_file_atomic((dir / "tutorial.sh").string(), "set -euo pipefail\ncd " + dir.string() + "\n" + tutorial_script());
  const Cmd c = run("bash " + (dir / "tutorial.sh").string());
  INFO(c.out);
  REQUIRE(c.rc == 0);
  // The refused move said why and left the file alone; the delete removed component 8.
  CHECK(c.out.find("popup90: refused: the edit would break") != std::string::npos);
  CHECK(c.out.find("connectivity") != std::string::npos);
  CHECK(c.out.find("deleted component 8") != std::string::npos);
  CHECK(c.out.find("all constraints hold") != std::string::npos);
  CHECK(c.out.find("printable") != std::string::npos);
  CHECK(c.out.find("NOT printable") == std::string::npos);

  const fs::path work = dir / "my-bunny";
  const Design d = load_design((work / "bunny.popup.json").string());
  REQUIRE(d.components.size() == 7);
  CHECK(!d.find(8));
  CHECK(d.find(5)->parent == 1);
  CHECK(d.find(5)->fold == FoldKind::horizontal);
  CHECK(d.find(3)->width == doctest::Approx(17.6).epsilon(1e-4));  // resized after the default add
  CHECK(d.find(3)->depth == doctest::Approx(24.7).epsilon(1e-4));
  // The file is in the canonical layout: written back it does not change.
  CHECK(design_to_json(d) == read_text_file((work / "bunny.popup.json").string()));

  // The print: one closed manifold piece, flat on the bed, the size of the card.
  const Mesh m = read_stl((work / "out/bunny.stl").string());
  const MeshReport r = analyze(m);
  INFO(r.summary());
  CHECK(r.closed_manifold());
  CHECK(r.components == 1);
  const Kinematics k(d);
  const Rect card = k.card();
  CHECK(r.bbox.min.z == doctest::Approx(0).epsilon(1e-6));
  CHECK(r.bbox.min.x == doctest::Approx(card.x0).epsilon(1e-4));
  CHECK(r.bbox.max.x == doctest::Approx(card.x1).epsilon(1e-4));
  CHECK(r.bbox.min.y == doctest::Approx(card.y0).epsilon(1e-4));
  CHECK(r.bbox.max.y == doctest::Approx(card.y1).epsilon(1e-4));
  // Relief: well above the bare card (card area x T) and below the card's box.
  const double slab = card.width() * card.length() * d.print.T;
  CHECK(r.volume > 1.3 * slab);
  CHECK(r.volume < card.width() * card.length() * r.bbox.max.z);
  for (const char* png : {"bunny.folded.png", "bunny.print.png"}) CHECK(fs::file_size(work / "out" / png) > 10000);
}

TEST_CASE("design loop: watch regenerates on each change; refused edits leave the file as it was") {
  const fs::path dir = scratch("watch");
  const std::string design = (dir / "d.popup.json").string(), out = (dir / "out").string();
  REQUIRE(run(bin + " init --base 80,50,40 -o " + design).rc == 0);
  REQUIRE(run(bin + " add " + design + " --on base").rc == 0);
  const std::string before = read_text_file(design);

  // Refused: the edit breaks a constraint; the file is byte for byte what it was.
  Cmd c = run(bin + " resize " + design + " 1 --height 1");
  CHECK(c.rc == 1);
  CHECK(c.out.find("component 1: minimum height: height 1.0 < T = 2.0") != std::string::npos);
  CHECK(read_text_file(design) == before);
  c = run(bin + " move " + design + " 1 --dx 100");
  CHECK(c.rc == 1);
  CHECK(read_text_file(design) == before);
  c = run(bin + " add " + design + " --on 9.vertical");
  CHECK(c.rc == 2);
  CHECK(c.out.find("component 9 is not in") != std::string::npos);
  CHECK(read_text_file(design) == before);

  // watch: three updates (start, a valid edit, an invalid one), then it stops by itself.
  const std::string log = (dir / "watch.log").string();
  std::thread watcher([&] {
    std::system((bin + " watch " + design + " -o " + out + " --count 3 --interval 0.05 > " + log + " 2>&1").c_str());
  });
  const fs::path scad = fs::path(out) / "d.scad";
  REQUIRE(wait_for([&] { return fs::exists(scad); }, 10));
  const std::string first = read_text_file(scad.string());
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // a new modification time
  REQUIRE(run(bin + " resize " + design + " 1 --width 30").rc == 0);
  REQUIRE(wait_for([&] { return read_text_file(scad.string()) != first; }, 10));
  const std::string second = read_text_file(scad.string());
  write_file_atomic((dir / "valid.popup.json").string(), read_text_file(design));
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  REQUIRE(run(bin + " resize " + design + " 1 --height 1 --allow-invalid").rc == 0);
  watcher.join();
  const std::string w = read_text_file(log);
  INFO(w);
  CHECK(std::count(w.begin(), w.end(), '\n') >= 4);
  CHECK(w.find("1 component, all constraints hold; wrote") != std::string::npos);
  CHECK(w.find("minimum height") != std::string::npos);
  CHECK(w.find("not updated") != std::string::npos);
  CHECK(read_text_file(scad.string()) == second);  // the invalid design did not replace it
  CHECK(read_text_file((fs::path(out) / "d.check.txt").string()).find("minimum height") != std::string::npos);

  // The regenerated .scad is the edited design: openscad renders it to the solid the native
  // engine makes of the design as it was then (width 30); highlight offers ids up to 1.
  CHECK(second.find("highlight = 0; // [0:1:1]") != std::string::npos);
  const Mesh m = openscad_render(scad.string(), (dir / "d.stl").string(), {});
  const MeshReport r = analyze(m);
  CHECK(r.closed_manifold());
  CHECK(r.components == 1);
  REQUIRE(run(bin + " render " + (dir / "valid.popup.json").string() + " --engine native -q -o " +
              (dir / "valid.stl").string())
              .rc == 0);
  const MeshReport n = analyze(read_stl((dir / "valid.stl").string()));
  CHECK(r.volume == doctest::Approx(n.volume).epsilon(1e-6));
  CHECK(r.bbox.max.y == doctest::Approx(n.bbox.max.y).epsilon(1e-6));
  CHECK(load_design((dir / "valid.popup.json").string()).components[0].width == 30);
}

TEST_CASE("design loop: watch reuses what an edit left alone, and writes what a fresh generate writes") {
  // Between updates watch keeps the native engine's solids (keyed by content) and the target as
  // read: after an edit of the design and then of the target file, its .scad must be the one a
  // fresh process makes of the same files.
  const fs::path dir = scratch("watch_target");
  const fs::path src = fs::path(POPUP90_SOURCE_DIR) / "examples/bunny";
  REQUIRE_MESSAGE(fs::exists(src / "bunny.off"), "examples/bunny/bunny.off is missing: run scripts/make_targets.sh");
  const std::string design = (dir / "bunny.popup.json").string(), out = (dir / "out").string();
  fs::copy_file(src / "bunny.popup.json", design, fs::copy_options::overwrite_existing);
  fs::copy_file(src / "bunny.off", dir / "bunny.off", fs::copy_options::overwrite_existing);
  const std::string log = (dir / "watch.log").string();
  // Bounded, and joined on every way out of the test (a failed REQUIRE too).
  std::thread watcher([&] {
    std::system(
        ("timeout 120 " + bin + " watch " + design + " -o " + out + " --count 3 --interval 0.05 > " + log + " 2>&1")
            .c_str());
  });
  struct Join {
    std::thread& t;
    ~Join() {
      if (t.joinable()) t.join();
    }
  } join{watcher};
  const fs::path scad = fs::path(out) / "bunny.scad";
  REQUIRE(wait_for([&] { return fs::exists(scad); }, 30));
  const std::string first = read_text_file(scad.string());
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));      // a new modification time
  REQUIRE(run(bin + " resize " + design + " 7 --width 4").rc == 0);  // a leaf (4.5 mm wide)
  REQUIRE(wait_for([&] { return read_text_file(scad.string()) != first; }, 30));
  const std::string resized = read_text_file(scad.string());
  // The target shrinks by 3 % about the origin of its file: another mesh, same design file.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  std::string off;
  {
    std::istringstream in(read_text_file((src / "bunny.off").string()));
    std::string line;
    std::getline(in, line), off += line + "\n";
    std::getline(in, line), off += line + "\n";
    const int nv = std::stoi(line);
    for (int i = 0; i < nv && std::getline(in, line); ++i) {
      std::istringstream v(line);
      double x, y, z;
      v >> x >> y >> z;
      char buf[128];
      std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", 0.97 * x, 0.97 * y, 0.97 * z);
      off += buf;
    }
    while (std::getline(in, line)) off += line + "\n";
  }
  write_file_atomic((dir / "bunny.off").string(), off);
  REQUIRE(wait_for([&] { return read_text_file(scad.string()) != resized; }, 30));
  watcher.join();
  const std::string w = read_text_file(log);
  INFO(w);
  CHECK(std::count(w.begin(), w.end(), '\n') >= 4);
  REQUIRE(run(bin + " generate " + design + " -o " + (dir / "fresh").string()).rc == 0);
  CHECK(read_text_file((dir / "fresh" / "bunny.scad").string()) == read_text_file(scad.string()));
  CHECK(read_text_file((dir / "fresh" / "bunny.target.stl").string()) ==
        read_text_file((fs::path(out) / "bunny.target.stl").string()));
}
