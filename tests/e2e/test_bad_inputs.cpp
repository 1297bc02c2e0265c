// The bad-input corpus (tests/bad/cases.json): every case runs the real popup90 binary and must
// exit with its code and print its message. What was in its output folder before stays exactly as
// it was (an input that is refused, a tool that fails, a file popup90 must not replace: no output
// is written, none half-written, no temporary file left), except the files the case `writes`.
//
// A case: "run" (popup90's arguments; {out} its output folder, {bin} the binary), optional "setup"
// (sh commands run first in the corpus folder, e.g. to make a FIFO or a 100,000-deep array),
// "prefix" (before the binary: `env -u HOME`), "after" (sh that must succeed afterwards),
// "writes" (files of {out} it may create or change), "seconds" (it is stopped after that long:
// a hang fails it), "max_output" (bytes it may print).
#include <chrono>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "checks.hpp"

using namespace popup90;
using namespace popup90::test;
namespace fs = std::filesystem;

namespace {

std::string substitute(std::string s, const fs::path& out) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{out}", out.string()}, {"{bin}", POPUP90_BIN}})
    for (size_t at; (at = s.find(key)) != std::string::npos;) s.replace(at, key.size(), value);
  return s;
}

// Every file under `dir` with its content.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    files[fs::relative(e.path(), dir).string()] =
        e.is_regular_file() ? read_text_file(e.path().string()) : "<not a file>";
  return files;
}

}  // namespace

TEST_CASE("bad inputs: every case of tests/bad gets its exit code and message, and changes nothing it must not") {
  const fs::path src = fs::path(POPUP90_SOURCE_DIR) / "tests" / "bad";
  const fs::path work = fs::absolute("bad_corpus");
  fs::remove_all(work);
  fs::copy(src, work, fs::copy_options::recursive);
  // The open elephant comes from Debian's libcgal-demo (not committed).
  const Cmd tar = run("tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -C " + work.string() +
                      " --strip-components=2 data/meshes/elephant-with-holes.off");
  REQUIRE_MESSAGE(tar.rc == 0, "libcgal-demo's data.tar.gz is missing: scripts/setup.sh installs libcgal-demo\n"
                                   << tar.out);
  const auto cases = nlohmann::json::parse(read_text_file((src / "cases.json").string()));
  CHECK(cases.size() >= 100);
  const fs::path cwd = fs::current_path();
  fs::current_path(work);
  for (const auto& c : cases) {
    const std::string name = c["case"];
    CAPTURE(name);
    const fs::path out = work / ("out_" + name);
    if (c.contains("setup")) {
      const Cmd s = run("(" + substitute(c["setup"], out) + ")");
      INFO(s.out);
      REQUIRE_MESSAGE(s.rc == 0, "setup failed");
    }
    const auto before = snapshot(out);
    const int seconds = c.value("seconds", 120);
    const auto t0 = std::chrono::steady_clock::now();
    const Cmd r =
        run("timeout -s KILL " + std::to_string(seconds) + " " + substitute(c.value("prefix", std::string()), out) +
            " " + std::string(POPUP90_BIN) + " " + substitute(c["run"], out));
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    INFO(r.out.substr(0, 4000));
    CHECK_MESSAGE(took < seconds, "stopped after " << seconds << " s: it hung");
    CHECK(r.rc == c["exit"].get<int>());
    const std::string expect = substitute(c["stderr"], out);
    CHECK_MESSAGE(r.out.find(expect) != std::string::npos, "expected: " << expect);
    if (c.contains("max_output")) CHECK(r.out.size() <= c["max_output"].get<size_t>());
    // Nothing else changed: the files it may write, and only those.
    std::set<std::string> writes;
    for (const auto& w : c.value("writes", nlohmann::json::array())) writes.insert(w.get<std::string>());
    const auto after = snapshot(out);
    for (const auto& [f, text] : before)
      if (!writes.count(f)) {
        CHECK_MESSAGE(after.count(f), "removed: " << f);
        CHECK_MESSAGE((!after.count(f) || after.at(f) == text), "changed: " << f);
      }
    for (const auto& [f, text] : after) {
      CHECK_MESSAGE((before.count(f) || writes.count(f)), "left behind: " << f);
      CHECK_MESSAGE(f.find(".popup90-") == std::string::npos, "temporary file left behind: " << f);
    }
    for (const auto& e : fs::directory_iterator(work))
      CHECK_MESSAGE(e.path().filename().string().find(".popup90-") == std::string::npos,
                    "temporary file left: " << e.path());
    if (c.contains("after")) {
      const Cmd a = run("(" + substitute(c["after"], out) + ")");
      CHECK_MESSAGE(a.rc == 0, "after: " << c["after"].get<std::string>() << "\n" << a.out);
    }
  }
  fs::current_path(cwd);
}
