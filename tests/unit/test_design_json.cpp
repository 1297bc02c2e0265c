#include <doctest/doctest.h>

#include <string>

#include "popup90/base/error.hpp"
#include "popup90/model/design.hpp"
#include "popup90/model/design_json.hpp"

using namespace popup90;

namespace {

const char* kGood = R"({
  "format": "popup90/1", "name": "t",
  "base": {"width": 100, "height": 70, "depth": 50},
  "components": [
    {"id": 2, "parent": 1, "fold": "vertical", "x": 10, "width": 20, "height": 20, "depth": 10},
    {"id": 1, "parent": 0, "fold": "base", "x": 15, "width": 70, "height": 40, "depth": 30}
  ]
})";

// The error message produced by parsing `text`, "" if it parses.
std::string error_of(const std::string& text) {
  try {
    parse_design(text, "d.popup.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string with(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const auto pos = s.find(from);
  REQUIRE(pos != std::string::npos);
  return s.replace(pos, from.size(), to);
}

}  // namespace

TEST_SUITE("design") {
  TEST_CASE("a valid design parses, parents are sorted before children, defaults apply") {
    const Design d = parse_design(kGood, "d.popup.json");
    REQUIRE(d.components.size() == 2);
    CHECK(d.components[0].id == 1);
    CHECK(d.components[1].fold == FoldKind::vertical);
    CHECK(d.print.T == 2.0);
    CHECK(d.print.g_f == 0.5);
    CHECK(!d.target);
  }

  TEST_CASE("target.repair: true unless the design says false, and written only then") {
    const std::string base = R"({"format": "popup90/1", "base": {"width": 80, "height": 50, "depth": 40},
      "components": [], "target": {"file": "t.stl")";
    const Design on = parse_design(base + "}}", "on.popup.json");
    CHECK(on.target->repair);
    CHECK(design_to_json(on).find("repair") == std::string::npos);
    const Design off = parse_design(base + R"(, "repair": false}})", "off.popup.json");
    CHECK_FALSE(off.target->repair);
    CHECK(design_to_json(off).find("\"repair\": false") != std::string::npos);
    CHECK_FALSE(parse_design(design_to_json(off), "again.popup.json").target->repair);
  }

  TEST_CASE("errors name the file and the JSON path") {
    CHECK(error_of(with("\"depth\": 10", "\"depth\": -1")) == "d.popup.json: components[0].depth: must be > 0, got -1");
    CHECK(error_of(with("\"depth\": 10", "\"depth\": \"10\"")) ==
          "d.popup.json: components[0].depth: expected a number, got \"10\"");
    CHECK(error_of(with("\"depth\": 10", "\"deph\": 10")).find("components[0].deph: unknown key") != std::string::npos);
    CHECK(error_of(with("\"x\": 10,", "")) == "d.popup.json: components[0]: missing required key \"x\"");
    CHECK(error_of(with("\"width\": 100", "\"width\": 1e308")).find("base.width: is 1e+308 mm, more than") !=
          std::string::npos);
    CHECK(error_of(with("\"width\": 100", "\"width\": 0")) == "d.popup.json: base.width: must be > 0, got 0");
    CHECK(error_of(with("\"id\": 1, \"parent\": 0", "\"id\": 2, \"parent\": 0")) ==
          "d.popup.json: components[1].id: duplicate id 2 (also components[0])");
    CHECK(error_of(with("\"id\": 2", "\"id\": 2.5")) == "d.popup.json: components[0].id: expected an integer, got 2.5");
    CHECK(error_of(with("\"parent\": 1", "\"parent\": 9")) ==
          "d.popup.json: components[0].parent: parent 9 is not a component of this design");
    CHECK(error_of(with("\"fold\": \"vertical\"", "\"fold\": \"base\"")) ==
          "d.popup.json: components[0].fold: fold \"base\" is only for children of the base (parent 0), parent is 1");
    CHECK(error_of(with("\"fold\": \"base\"", "\"fold\": \"vertical\"")) ==
          "d.popup.json: components[1].fold: a child of the base (parent 0) must use fold \"base\"");
    CHECK(error_of(with("\"fold\": \"vertical\"", "\"fold\": \"sideways\"")).find("components[0].fold: must be") !=
          std::string::npos);
    CHECK(error_of(with("popup90/1", "popup90/7")).find("format: unsupported format") != std::string::npos);
    CHECK(error_of(with("\"name\": \"t\",", "\"name\": \"t\", \"name\": \"u\",")) ==
          "d.popup.json: name: duplicate key");
    CHECK(error_of(with("\"height\": 20,", "\"height\": 20, \"height\": 21,")) ==
          "d.popup.json: components[0].height: duplicate key");
    CHECK(error_of(with("\"components\": [", "\"print\": {\"T\": 2, \"T_f\": 2}, \"components\": [")) ==
          "d.popup.json: print.T_f: hinge thickness T_f = 2.0 must be less than the patch thickness T = 2.0");
    CHECK(error_of(with("{\"id\": 2", "{\"id\": 2,,")).find("d.popup.json:5:") == 0);
    CHECK(error_of("[1, 2]") == "d.popup.json: expected a JSON object at the top level");
  }

  TEST_CASE("cycles are refused") {
    const std::string cyc = R"({"format": "popup90/1", "base": {"width": 10, "height": 10, "depth": 10}, "components": [
      {"id": 1, "parent": 2, "fold": "vertical", "x": 0, "width": 1, "height": 1, "depth": 1},
      {"id": 2, "parent": 1, "fold": "vertical", "x": 0, "width": 1, "height": 1, "depth": 1}]})";
    CHECK(error_of(cyc).find("form a cycle") != std::string::npos);
  }

  TEST_CASE("design_to_json round-trips") {
    Design d = parse_design(kGood, "d.popup.json");
    d.target = Target{"bunny.stl", 10, "y", {1, 2, 3}};
    const Design e = parse_design(design_to_json(d), "again.popup.json");
    REQUIRE(e.components.size() == d.components.size());
    for (size_t i = 0; i < e.components.size(); ++i) {
      CHECK(e.components[i].id == d.components[i].id);
      CHECK(e.components[i].x == d.components[i].x);
      CHECK(e.components[i].depth == d.components[i].depth);
    }
    REQUIRE(e.target);
    CHECK(e.target->up == "y");
    CHECK(e.target->translate[2] == 3);
    CHECK(e.name == "t");
  }
}
