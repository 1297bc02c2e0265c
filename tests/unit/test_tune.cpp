// Sweeps and plate layout of `popup90 calibrate`, and profiles with their parameter sets, in memory
// and in scratch files (the plate itself is rendered by tests/e2e/test_tune.cpp).
#include <doctest/doctest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"
#include "popup90/model/profiles.hpp"
#include "popup90/pipeline/calibrate.hpp"
#include "popup90/scad/calibration_scad.hpp"

using namespace popup90;
namespace fs = std::filesystem;

TEST_SUITE("tune") {
  TEST_CASE("a sweep counts like calibrate.scad: `to` included despite rounding, one value without a step") {
    CHECK(parse_sweep("1:0.5:3", "--T").values() == std::vector<double>{1, 1.5, 2, 2.5, 3});
    const auto g = parse_sweep("0.1:0.2:0.7", "--g_f").values();
    REQUIRE(g.size() == 4);  // 0.1 + 3 * 0.2 = 0.7000000000000001 still counts
    CHECK(g.back() == doctest::Approx(0.7));
    CHECK(parse_sweep("2", "--T").values() == std::vector<double>{2});
    CHECK(parse_sweep("1:0.4:2", "--T").values().size() == 3);  // 1, 1.4, 1.8: 2 is not reached
    CHECK_THROWS_WITH_AS(parse_sweep("1:2", "--T"), "--T 1:2: expected FROM:STEP:TO (e.g. 1:0.5:3) or one value, in mm",
                         Error);
    CHECK_THROWS_WITH_AS(parse_sweep("0:1:2", "--T"), "--T 0:1:2: values must be lengths in (0, 100] mm", Error);
    CHECK_THROWS_WITH_AS(parse_sweep("1:0:2", "--T"), "--T 1:0:2: need FROM <= TO and a STEP > 0", Error);
    CHECK_THROWS_AS(parse_sweep("0.1:0.05:5", "--g_f"), Error);  // 99 values
  }

  TEST_CASE("the plate's size: columns of g_f, rows of T plus the convex / g-gap row") {
    Plate p;  // 5 x 4 pieces of 24 x (28 + g_f), 4 mm apart
    CHECK(p.pieces() == 22);
    CHECK(p.size()[0] == doctest::Approx(4 * 28 - 4));
    CHECK(p.size()[1] == doctest::Approx(6 * (28 + 0.7 + 4) - 4));
    CHECK_NOTHROW(check_plate(p));
    p.g_f = parse_sweep("0.3", "--g_f");  // one column: the last row still needs two
    CHECK(p.size()[0] == doctest::Approx(2 * 28 - 4));
    p.fixed.bed = {100, 100, 100};
    CHECK_THROWS_WITH_AS(check_plate(p), doctest::Contains("does not fit the bed (100 x 100 mm)"), Error);
    p.fixed.bed = {220, 220, 250};
    p.fixed.T_f = 1;
    CHECK_THROWS_WITH_AS(check_plate(p), "T_f = 1 must be between 0 and the thinnest T, 1", Error);
    const std::string scad = emit_calibration_scad(Plate{});
    CHECK(scad.find("T_sweep = [1, 0.5, 3]; // [0:0.05:5]") != std::string::npos);
    CHECK(scad.find("g_f_sweep = [0.1, 0.2, 0.7];") != std::string::npos);
    CHECK(scad.find("use <popup90.scad>") != std::string::npos);
  }

  TEST_CASE("profiles: saved, updated, applied under -D, deleted; parameter sets keep the maker's own") {
    const fs::path dir = fs::absolute("tune_profiles");
    fs::remove_all(dir);
    const std::string path = (dir / "popup90/profiles.json").string();
    CHECK(load_profiles(path).empty());
    save_profile({"pla-ish", {{"T", 2.4}, {"g_f", 0.3}}}, path);
    const Profile p = save_profile({"pla-ish", {{"T_f", 0.25}}}, path);
    CHECK(p.summary() == "T 2.4, T_f 0.25, g_f 0.3");
    CHECK(find_profile("pla-ish", path).values == p.values);
    std::map<std::string, double> o{{"T", 3.0}};  // as -D T=3
    apply_profile(p, o);
    CHECK(o == std::map<std::string, double>{{"T", 3.0}, {"T_f", 0.25}, {"g_f", 0.3}});
    CHECK_THROWS_WITH_AS(save_profile({"x", {{"depth", 1.0}}}, path),
                         doctest::Contains("unknown print parameter \"depth\""), Error);
    CHECK_THROWS_WITH_AS(find_profile("nope", path), doctest::Contains("(saved: pla-ish)"), Error);
    CHECK_THROWS_AS(check_profile_name("a/b"), Error);

    const std::string sets = (dir / "x.json").string();
    const auto write_parameter_sets = [](const std::string& path, const std::vector<Profile>& sets,
                                         const std::vector<std::string>& keys) {
      const std::optional<std::string> old = file_exists(path) ? std::optional(read_text_file(path)) : std::nullopt;
      write_file_atomic(path, parameter_sets_text(old, path, sets, keys, false));
    };
    write_parameter_sets(sets, {{"design", {{"T", 2.0}}}, p}, {"T", "g_f"});
    auto j = nlohmann::json::parse(read_text_file(sets));
    CHECK(j["parameterSets"]["pla-ish"] == nlohmann::json{{"T", "2.4"}, {"g_f", "0.3"}});  // T_f not among the keys
    j["parameterSets"]["mine"] = {{"T", "9"}};
    write_file_atomic(sets, j.dump());
    delete_profile("pla-ish", path);
    CHECK(load_profiles(path).empty());
    write_parameter_sets(sets, {{"design", {{"T", 2.5}}}}, {"T"});
    j = nlohmann::json::parse(read_text_file(sets));
    CHECK(j["parameterSets"].size() == 2);  // design and mine; pla-ish was ours and is gone
    CHECK(j["parameterSets"]["design"]["T"] == "2.5");
    CHECK(j["parameterSets"]["mine"]["T"] == "9");
  }
}
