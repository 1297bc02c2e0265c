// The design loop's edits (popup90 init / add / resize / move / delete / list) on designs in memory.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "helpers.hpp"
#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"
#include "popup90/model/constraints.hpp"
#include "popup90/model/design_edit.hpp"
#include "popup90/model/design_json.hpp"

using namespace popup90;
using namespace popup90::test;

namespace {

// The `single` example: base 80 x 50 x 40, one component at x 20..60 (height 30, depth 20).
Design single() { return make_design({80, 50, 40}, {{1, 0, FoldKind::base, 20, 40, 30, 20}}); }

bool valid(const Design& d) { return check_constraints(d, Kinematics(d)).empty(); }

double abs_x0(const Design& d, int id) { return Kinematics(d).component(id).x0; }

}  // namespace

TEST_SUITE("edit") {
  TEST_CASE("every shipped example is written back exactly as it is stored (stable formatting)") {
    size_t n = 0;
    for (const auto& e : std::filesystem::recursive_directory_iterator(examples_dir())) {
      if (e.path().string().find(".popup.json") == std::string::npos) continue;
      const std::string text = read_text_file(e.path().string());
      INFO(e.path());
      CHECK(design_to_json(parse_design(text, e.path().string())) == text);
      ++n;
    }
    CHECK(n >= 7);
  }

  TEST_CASE("lengths keep the decimals they were written with") {
    Design d = single();
    d.components[0].width = quantize(30.4);
    d.components[0].x = quantize(-0.35);
    d.base.height = quantize(73.483635);
    const std::string t = design_to_json(d);
    CHECK(t.find("\"width\": 30.4,") != std::string::npos);
    CHECK(t.find("\"x\": -0.35,") != std::string::npos);
    CHECK(t.find("\"height\": 73.4836,") != std::string::npos);  // the same grid point, shortest text
    CHECK(parse_design(t, "t.popup.json").base.height == d.base.height);
  }

  TEST_CASE("free spans of a fold leave g beside each child") {
    const Design d = tree_design();  // component 1 at 15..85 on the base; 2 on 1.vertical at 10..30
    const Kinematics k(d);
    const auto base = free_spans(d, k, {0, FoldKind::base});
    REQUIRE(base.size() == 2);
    CHECK(base[0].x0 == 0);
    CHECK(base[0].x1 == doctest::Approx(14.5));
    CHECK(base[1].x0 == doctest::Approx(85.5));
    CHECK(base[1].x1 == 100);
    const auto v1 = free_spans(d, k, {1, FoldKind::vertical});  // relative to x0 = 15, u = 70
    REQUIRE(v1.size() == 2);
    CHECK(v1[0].x1 == doctest::Approx(9.5));
    CHECK(v1[1].x0 == doctest::Approx(30.5));
    CHECK(v1[1].x1 == doctest::Approx(70));
  }

  TEST_CASE("add: the paper's default proportions, centred on the longest free span") {
    Design d = single();
    // V fold of component 1: 40 long, wall a = 30, floor w_F - b = 40 - 20 = 20.
    const int id = add_component(d, parse_fold_ref(d, "1.vertical"), {});
    CHECK(id == 2);
    const Component& c = *d.find(2);
    CHECK(c.parent == 1);
    CHECK(c.fold == FoldKind::vertical);
    CHECK(c.width == doctest::Approx(32));     // 0.8 x 40
    CHECK(c.height == doctest::Approx(10.5));  // 0.35 x 30
    CHECK(c.depth == doctest::Approx(7));      // 0.35 x 20
    CHECK(c.x == doctest::Approx(4));          // centred: (40 - 32) / 2
    CHECK(valid(d));
    // On the base: free 0..19.5 and 60.5..80 (equal); the first is used, 0.8 x 19.5 = 15.6 wide.
    add_component(d, parse_fold_ref(d, "base"), {});
    const Component& b = *d.find(3);
    CHECK(b.width == doctest::Approx(15.6));
    CHECK(b.height == doctest::Approx(17.5));           // 0.35 x 50
    CHECK(b.depth == doctest::Approx(14));              // 0.35 x 40
    CHECK(std::abs(b.x + b.width / 2 - 9.75) < 0.051);  // centred, on the 0.1 mm grid
    CHECK(valid(d));
  }

  TEST_CASE("add --at: centred there, no wider than fits; explicit sizes are kept") {
    Design d = single();
    add_component(d, parse_fold_ref(d, "base"), {70.0, std::nullopt, std::nullopt, std::nullopt});
    const Component& c = *d.find(2);
    // Span 60.5..80 around 70: 0.8 x 19.5 = 15.6 > 2 x (70 - 60.5) = 19, so 15.6 wide, centred at 70.
    CHECK(c.x + c.width / 2 == doctest::Approx(70));
    CHECK(c.width == doctest::Approx(15.6));
    add_component(d, parse_fold_ref(d, "base"), {3.0, std::nullopt, std::nullopt, std::nullopt});
    CHECK(d.find(3)->width == doctest::Approx(6));  // 3 mm room on the left of the centre
    CHECK(d.find(3)->x == doctest::Approx(0));
    add_component(d, parse_fold_ref(d, "1.horizontal"), {50.0, 10.0, 5.0, 6.0});
    CHECK(abs_x0(d, 4) == doctest::Approx(45));
    CHECK(d.find(4)->width == 10);
    CHECK(valid(d));
    // A centre on a neighbour has no room.
    CHECK_THROWS_WITH_AS(add_component(d, parse_fold_ref(d, "base"), {40.0, {}, {}, {}}),
                         doctest::Contains("is taken there by another component"), Error);
  }

  TEST_CASE("fold names are checked") {
    const Design d = single();
    CHECK_THROWS_WITH_AS(parse_fold_ref(d, "7.vertical"), doctest::Contains("component 7 is not in"), Error);
    CHECK_THROWS_WITH_AS(parse_fold_ref(d, "1.side"), doctest::Contains("expected a fold: base, ID.vertical"), Error);
    CHECK_THROWS_WITH_AS(parse_fold_ref(d, "vertical"), doctest::Contains("expected a fold"), Error);
    CHECK(parse_fold_ref(d, "1.horizontal").kind == FoldKind::horizontal);
  }

  TEST_CASE("resize: width about the centre, children stay where they are") {
    Design d = tree_design();
    const double child = abs_x0(d, 2), grandchild = abs_x0(d, 4), other = abs_x0(d, 3);
    resize_component(d, 1, {60.0, 45.0, std::nullopt});
    CHECK(abs_x0(d, 1) == doctest::Approx(20));  // 15..85 -> 20..80
    CHECK(d.find(1)->height == 45);
    CHECK(d.find(1)->depth == 30);
    CHECK(abs_x0(d, 2) == doctest::Approx(child));
    CHECK(abs_x0(d, 3) == doctest::Approx(other));
    CHECK(abs_x0(d, 4) == doctest::Approx(grandchild));
  }

  TEST_CASE("move: the component and everything on it") {
    Design d = tree_design();
    const double x2 = abs_x0(d, 2), x4 = abs_x0(d, 4);
    move_component(d, 1, -5);
    CHECK(abs_x0(d, 1) == doctest::Approx(10));
    CHECK(abs_x0(d, 2) == doctest::Approx(x2 - 5));
    CHECK(abs_x0(d, 4) == doctest::Approx(x4 - 5));
  }

  TEST_CASE("delete: the component and its descendants, nothing else") {
    Design d = tree_design();
    const auto gone = delete_component(d, 2);
    CHECK(gone == std::vector<int>{2, 4});
    REQUIRE(d.components.size() == 2);
    CHECK(d.find(1));
    CHECK(d.find(3));
    CHECK(delete_component(d, 1) == std::vector<int>{1, 3});
    CHECK(d.components.empty());
    CHECK_THROWS_AS(delete_component(d, 1), Error);
  }

  TEST_CASE("list: the tree with sizes, fold positions and free spans in X") {
    const std::string t = tree_text(tree_design());
    CHECK(t.find("test: base 100 x 70 x 50 mm") != std::string::npos);
    CHECK(t.find("base fold at y 0, z 0, x 0..100 (wall 70, floor 50): free x 0..14.5, 85.5..100") !=
          std::string::npos);
    CHECK(t.find("├── 1 on base") == std::string::npos);  // the only child of the base is the last
    CHECK(t.find("└── 1 on base: x 15..85 (offset 15), width 70, height 40, depth 30") != std::string::npos);
    CHECK(t.find("1.vertical fold at y -30, z 0, x 15..85 (wall 40, floor 20): free x 15..24.5, 45.5..85") !=
          std::string::npos);
    CHECK(t.find("4 on 2.horizontal") != std::string::npos);
  }

  TEST_CASE("init: the base fold runs through the target, with the margin around it") {
    Design d = make_design({1, 1, 1}, {});
    d.target = Target{"m.stl", 1, "z", {0, 0, 0}};
    Box3 box{{-10, -20, 5}, {30, 10, 45}};  // 40 x 30 x 40
    fit_base_to_target(d, box, 5, 0.4);
    CHECK(d.base.width == 50);   // 40 + 2 x 5
    CHECK(d.base.depth == 23);   // 0.6 x 30 + 5
    CHECK(d.base.height == 44);  // 40 - 1 (sunk) + 5
    const auto& t = d.target->translate;
    CHECK(t[0] + (box.min.x + box.max.x) / 2 == doctest::Approx(25));  // centred
    CHECK(t[1] + box.max.y == doctest::Approx(12));                    // 0.4 x 30 behind the wall
    CHECK(t[2] + box.min.z == doctest::Approx(-kSink));                // bottom below the floor
  }
}
