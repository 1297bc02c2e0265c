// The file layer: atomic replacement (links, hard links, permissions), output sets (all or none,
// refusals first), stale temporaries, and the strict JSON reader's bounds.
#include <doctest/doctest.h>

#include <filesystem>

#include <sys/stat.h>
#include <unistd.h>

#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"
#include "popup90/base/json_reader.hpp"
#include "popup90/base/output_set.hpp"

using namespace popup90;
namespace fs = std::filesystem;

TEST_SUITE("files") {
  TEST_CASE("a replaced file keeps its links, its other names and its permissions") {
    const fs::path d = fs::absolute("files_replace");
    fs::remove_all(d);
    fs::create_directories(d / "real");
    write_file_atomic((d / "real/a.txt").string(), "one");
    fs::create_symlink("real/a.txt", d / "link.txt");
    write_file_atomic((d / "link.txt").string(), "two");
    CHECK(fs::is_symlink(d / "link.txt"));
    CHECK(read_text_file((d / "real/a.txt").string()) == "two");

    fs::create_hard_link(d / "real/a.txt", d / "hard.txt");
    chmod((d / "real/a.txt").c_str(), 0640);
    write_file_atomic((d / "hard.txt").string(), "three");
    CHECK(read_text_file((d / "real/a.txt").string()) == "three");
    CHECK(fs::hard_link_count(d / "hard.txt") == 2);
    struct stat st {};
    stat((d / "hard.txt").c_str(), &st);
    CHECK((st.st_mode & 0777) == 0640);

    write_file_atomic((d / "mode.txt").string(), "x");
    chmod((d / "mode.txt").c_str(), 0600);
    write_file_atomic((d / "mode.txt").string(), "y");  // replaced by rename: the mode is copied
    stat((d / "mode.txt").c_str(), &st);
    CHECK((st.st_mode & 0777) == 0600);

    fs::create_symlink("loop", d / "loop");
    CHECK_THROWS_WITH_AS(write_file_atomic((d / "loop").string(), "z"), doctest::Contains("symbolic link loop"), Error);
    CHECK(file_problem((d / "real").string()) == "is a folder, not a file");
    CHECK(file_problem((d / "none").string()) == "no such file");
    for (const auto& e : fs::directory_iterator(d))
      CHECK(e.path().filename().string().find(".popup90-") == std::string::npos);
  }

  TEST_CASE("an output set writes all or nothing, and refuses before any work") {
    const fs::path d = fs::absolute("files_set");
    fs::remove_all(d);
    {
      OutputSet out((d / "new").string(), {});
      out.plan("a.txt");
      write_file_atomic(out.staged("a.txt"), "A");
      CHECK(fs::exists(d / "new"));  // the staging folder lives inside it
    }                                // not committed: nothing stays, not even the folder it made
    CHECK(!fs::exists(d / "new"));

    fs::create_directories(d / "out");
    write_file_atomic((d / "out/a.txt").string(), "old a");
    write_file_atomic((d / "out/b.txt").string(), "old b");
    write_file_atomic((d / "out/input.txt").string(), "the input");
    const std::vector<OutputSet::Input> inputs{{(d / "out/input.txt").string(), "the design file"}};
    {
      OutputSet out((d / "out").string(), inputs);
      CHECK_THROWS_WITH_AS(out.plan("input.txt"), doctest::Contains("is the design file"), Error);
      fs::create_directories(d / "out/dir.txt");
      CHECK_THROWS_WITH_AS(out.plan("dir.txt"), doctest::Contains("is a folder, not a file"), Error);
      CHECK_THROWS_WITH_AS(out.plan(std::string(300, 'n')), doctest::Contains("more than the file system allows"),
                           Error);
      const OutputSet::Guard mine = [](const std::string& path, const std::string& text) {
        if (text != "old b") throw Error(path + ": changed");
      };
      out.plan("a.txt");
      out.plan("b.txt", mine);
      out.plan_merged("m.txt",
                      [](const std::optional<std::string>& old) { return old ? *old + "+" : std::string("first"); });
      write_file_atomic(out.staged("a.txt"), "new a");
      write_file_atomic(out.staged("b.txt"), "new b");
      // Changed by someone else before the commit: the guard refuses again, nothing is replaced.
      write_file_atomic((d / "out/b.txt").string(), "edited b");
      CHECK_THROWS_WITH_AS(out.commit(), doctest::Contains("b.txt: changed"), Error);
    }
    CHECK(read_text_file((d / "out/a.txt").string()) == "old a");
    CHECK(!fs::exists(d / "out/m.txt"));
    {
      OutputSet out((d / "out").string(), inputs);
      out.plan("a.txt");
      out.plan_merged("m.txt",
                      [](const std::optional<std::string>& old) { return old ? *old + "+" : std::string("first"); });
      write_file_atomic(out.staged("a.txt"), "new a");
      CHECK(out.unstaged("at " + out.staged("a.txt")) == "at " + (d / "out/a.txt").string());
      CHECK(out.commit().size() == 2);
    }
    CHECK(read_text_file((d / "out/a.txt").string()) == "new a");
    CHECK(read_text_file((d / "out/m.txt").string()) == "first");
    for (const auto& e : fs::directory_iterator(d / "out"))
      CHECK(e.path().filename().string().find(".popup90-") == std::string::npos);
  }

  TEST_CASE("temporaries of this host's processes that are gone are removed, others kept") {
    const fs::path d = fs::absolute("files_stale");
    fs::remove_all(d);
    fs::create_directories(d);
    // .popup90-HOST-PID-N.tmp: this host's prefix, from a fresh name.
    const std::string mine = fs::path(temp_name_in(d.string())).filename().string();
    const std::string host = mine.substr(0, mine.find("-" + std::to_string(getpid()) + "-") + 1);
    const fs::path dead = d / (host + "999999999-0.tmp"), alive = d / (host + std::to_string(getppid()) + "-0.tmp"),
                   elsewhere = d / ".popup90-otherhost-999999999-0.tmp";
    for (const auto& p : {dead, alive, elsewhere}) fs::create_directories(p);
    write_file_atomic((dead / "x.stl").string(), "x");
    write_file_atomic((d / "keep.txt").string(), "k");
    remove_stale_temps(d.string());
    CHECK(!fs::exists(dead));
    CHECK(fs::exists(alive));      // its process runs
    CHECK(fs::exists(elsewhere));  // its pid means nothing here
    CHECK(fs::exists(d / "keep.txt"));
    const FolderLock a((d / "keep.txt").string()), b((d / "keep.txt").string());  // nested in one process: free
  }

  TEST_CASE("the strict JSON reader bounds depth, strings and arrays while it parses, and quotes briefly") {
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    CHECK_THROWS_WITH_AS(parse_json_strict(deep, "f.json"), doctest::Contains("nested deeper than 32 levels"), Error);
    CHECK_THROWS_WITH_AS(parse_json_strict("{\"a\": \"" + std::string(5000, 'x') + "\"}", "f.json"),
                         doctest::Contains("f.json: a: a string of 5000 bytes, more than the limit of 4096"), Error);
    CHECK_THROWS_WITH_AS(parse_json_strict("{\"a\": 1, \"a\": 2}", "f.json"),
                         doctest::Contains("f.json: a: duplicate key"), Error);
    JsonLimits l;
    l.arrays["c"] = {3, "things"};
    CHECK_NOTHROW(parse_json_strict("{\"c\": [1, 2, 3], \"d\": [1, 2, 3, 4]}", "f.json", l));
    CHECK_THROWS_WITH_AS(parse_json_strict("{\"c\": [1, 2, 3, 4]}", "f.json", l),
                         doctest::Contains("f.json: c: more than 3 things, popup90's limit"), Error);
    CHECK_THROWS_WITH_AS(parse_json_strict("{\n\"a\": }", "f.json"),
                         doctest::Contains("f.json:2:6: invalid JSON: syntax error"), Error);
    CHECK(describe_json(nlohmann::json::parse("[1, [2], 3]")) == "an array of 3 values");
    CHECK(describe_json(nlohmann::json(std::string(100, 'a'))).size() < 50);
    CHECK(quote_text(std::string("a\0b\nc", 5)) == "\"a\\u0000b\\nc\"");
  }
}
