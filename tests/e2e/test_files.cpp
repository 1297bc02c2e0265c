// What popup90 promises about a maker's files, where it takes processes and timing to show
// (the single-process cases are in tests/bad/cases.json): concurrent edits and renders, signals
// to popup90 alone, and outputs that are the same bytes whatever was in the folder before.
#include <chrono>
#include <csignal>
#include <set>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "checks.hpp"

using namespace popup90;
using namespace popup90::test;
namespace fs = std::filesystem;

namespace {

const std::string bin = POPUP90_BIN;
const fs::path corpus = fs::path(POPUP90_SOURCE_DIR) / "tests" / "bad";

// Entries of `dir` (recursively) whose name shows a popup90 temporary file.
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> t;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return t;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".popup90-") != std::string::npos) t.push_back(e.path().string());
  return t;
}

// Gone, or a zombie nobody reaped yet: not running.
bool running(pid_t pid) {
  const Cmd c = run("ps -o stat= -p " + std::to_string(pid));
  return c.rc == 0 && !c.out.empty() && c.out[0] != 'Z';
}

pid_t spawn(const std::string& cmd) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + cmd + " > spawn.log 2>&1").c_str(), nullptr);
    _exit(127);
  }
  return pid;
}

// Waits for `path` to hold a pid (the fake tool writes it when it starts).
pid_t pid_in(const std::string& path) {
  for (int i = 0; i < 200; ++i) {
    std::error_code ec;
    if (fs::exists(path, ec) && fs::file_size(path, ec) > 0) return static_cast<pid_t>(std::stol(read_text_file(path)));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  FAIL("the fake tool never started");
  return 0;
}

}  // namespace

TEST_CASE("files: two edits of one design at once both land, with different ids") {
  fs::copy_file(example("tree"), "tree.popup.json", fs::copy_options::overwrite_existing);
  const size_t n0 = load_design("tree.popup.json").components.size();
  for (int round = 0; round < 20; ++round) {
    CAPTURE(round);
    fs::remove("a.out"), fs::remove("b.out");
    const Cmd both = run("(" + bin + " add tree.popup.json --on base > a.out 2>&1 & " + bin +
                         " add tree.popup.json --on base > b.out 2>&1 & wait)");
    REQUIRE(both.rc == 0);
    const std::string a = read_text_file("a.out"), b = read_text_file("b.out");
    INFO(a << b);
    const int ida = std::atoi(a.substr(a.find_last_of('\n', a.size() - 2) + 1).c_str());
    const int idb = std::atoi(b.substr(b.find_last_of('\n', b.size() - 2) + 1).c_str());
    CHECK(ida > 0);
    CHECK(idb > 0);
    CHECK(ida != idb);
    const Design d = load_design("tree.popup.json");
    CHECK(d.components.size() == n0 + 2);
    CHECK(d.find(ida));
    CHECK(d.find(idb));
    REQUIRE(run(bin + " delete tree.popup.json " + std::to_string(ida)).rc == 0);
    REQUIRE(run(bin + " delete tree.popup.json " + std::to_string(idb)).rc == 0);
  }
  CHECK(temporaries(".").empty());
  // Profiles likewise: two saves at once keep both.
  for (int round = 0; round < 10; ++round) {
    fs::remove("p.json");
    REQUIRE(run("(POPUP90_PROFILES=p.json " + bin + " profile save a" + std::to_string(round) +
                " --T 2.4 & POPUP90_PROFILES=p.json " + bin + " profile save b --g_f 0.3 & wait)")
                .rc == 0);
    const auto j = nlohmann::json::parse(read_text_file("p.json"));
    CHECK(j["profiles"].size() == 2);
  }
}

TEST_CASE("files: renders into one folder at once all succeed and leave one whole set") {
  fs::remove_all("together");
  // Three at a time, twenty times (each used fixed temporary names: 3 of 20 failed before).
  auto three = [](const std::string& engine, const std::string& stl) {
    std::string cmd;
    for (const char* t : {"2", "3", "2.5"})
      cmd += "(" + bin + " render " + example("single") + " -q " + engine + " -D T=" + t + " -o together/" + stl +
             " > " + t + ".out 2>&1; echo $? > " + t + ".rc) & ";
    run(cmd + "wait");
    for (const char* t : {"2", "3", "2.5"}) {
      INFO(read_text_file(std::string(t) + ".out"));
      CHECK(read_text_file(std::string(t) + ".rc") == "0\n");
    }
  };
  for (int round = 0; round < 20; ++round) {
    CAPTURE(round);
    three("", "single.stl");
    const MeshReport m = analyze(read_stl("together/single.stl"));
    CHECK(m.closed_manifold());
    CHECK(m.components == 1);
    // The report is the one of the STL beside it (one set, not a mix).
    const auto rep = nlohmann::json::parse(read_text_file("together/single.report.json"));
    CHECK(rep["print"]["T"].get<double>() == doctest::Approx(m.bbox.max.z));
  }
  // With the openscad CLI too (its raw STL went to one fixed name: 5 of 12 failed before).
  for (int round = 0; round < 4; ++round) {
    CAPTURE(round);
    three("--engine openscad", "os.stl");
    CHECK(analyze(read_stl("together/os.stl")).closed_manifold());
  }
  CHECK(temporaries("together").empty());
}

TEST_CASE("files: SIGTERM, SIGINT or SIGKILL to popup90 alone stops its tool and leaves no temporary file") {
  const std::string fake = (corpus / "fake_openscad_hangs.sh").string();
  for (int sig : {SIGTERM, SIGINT, SIGHUP, SIGKILL}) {
    CAPTURE(sig);
    fs::remove("fake_tool.pid");
    fs::remove_all("signalled");
    if (sig == SIGKILL) {  // an earlier complete set, to be found intact
      REQUIRE(run(bin + " render " + example("single") + " -q -o signalled/single.stl").rc == 0);
    }
    const std::string before = fs::exists("signalled/single.stl") ? read_text_file("signalled/single.stl") : "";
    const pid_t p = spawn(bin + " render " + example("single") + " -D T=3 --engine openscad --openscad " + fake +
                          " -o signalled/single.stl");
    const pid_t tool = pid_in("fake_tool.pid");
    CHECK(!temporaries("signalled").empty());  // it is at work: the staging folder exists
    kill(p, sig);
    int st = 0;
    waitpid(p, &st, 0);
    CHECK(WIFSIGNALED(st));
    CHECK(WTERMSIG(st) == sig);
    bool stopped = false;
    for (int i = 0; i < 40 && !stopped; ++i) {
      stopped = !running(tool);
      if (!stopped) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    CHECK_MESSAGE(stopped, "the tool outlived popup90");
    if (sig == SIGKILL) {
      // Nothing can clean up after SIGKILL; the next popup90 in the folder removes what is left.
      CHECK(read_text_file("signalled/single.stl") == before);
      CHECK(!temporaries("signalled").empty());
      REQUIRE(run(bin + " render " + example("single") + " -q -o signalled/single.stl").rc == 0);
    } else {
      CHECK(!fs::exists("signalled/single.stl"));
    }
    CHECK(temporaries("signalled").empty());
  }
}

TEST_CASE("files: outputs are the same bytes into a fresh folder and over an earlier set") {
  for (const std::string ex : {"single", "torus"}) {
    CAPTURE(ex);
    fs::remove_all("fresh"), fs::remove_all("again");
    REQUIRE(run(bin + " render " + example(ex) + " -q -o fresh/" + ex + ".stl").rc == 0);
    REQUIRE(run(bin + " render " + example(ex) + " -q -D T=3 -o again/" + ex + ".stl").rc ==
            0);  // an earlier, other set
    REQUIRE(run(bin + " render " + example(ex) + " -q -o again/" + ex + ".stl").rc == 0);
    for (const std::string ext : {".stl", ".svg", ".3mf", ".report.json", ".report.md", ".scad", ".json"}) {
      CAPTURE(ext);
      CHECK(read_text_file("fresh/" + ex + ext) == read_text_file("again/" + ex + ext));
    }
  }
}
