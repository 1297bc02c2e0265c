#include <doctest/doctest.h>

#include "helpers.hpp"
#include "popup90/model/constraints.hpp"
#include "popup90/model/design.hpp"

using namespace popup90;
using test::make_design;

namespace {

std::vector<Violation> check(const Design& d) { return check_constraints(d, Kinematics(d)); }

// Exactly one violation, of `rule`; returns its text.
std::string only(const Design& d, Rule rule) {
  const auto v = check(d);
  for (const auto& x : v) MESSAGE(x.str());
  REQUIRE(v.size() == 1);
  CHECK(v[0].rule == rule);
  return v[0].str();
}

const Base kBase{100, 70, 50};

}  // namespace

TEST_SUITE("constraints") {
  TEST_CASE("the examples and a deep tree pass") {
    CHECK(check(test::tree_design()).empty());
    CHECK(check(make_design(kBase, {{1, 0, FoldKind::base, 15, 70, 40, 30}})).empty());
  }

  TEST_CASE("minimum height: every patch and the free length it leaves >= T") {
    CHECK(only(make_design(kBase, {{1, 0, FoldKind::base, 20, 30, 1.5, 20}}), Rule::minimum_height) ==
          "component 1: minimum height: height 1.5 < T = 2.0");
    CHECK(only(make_design(kBase, {{1, 0, FoldKind::base, 20, 30, 20, 1.9}}), Rule::minimum_height) ==
          "component 1: minimum height: depth 1.9 < T = 2.0");
    CHECK(only(make_design(kBase, {{1, 0, FoldKind::base, 20, 30, 20, 49}}), Rule::minimum_height) ==
          "component 1: minimum height: depth 49.0 leaves 1.0 of the 50.0 mm floor in front, < T = 2.0");
    CHECK(only(make_design(kBase, {{1, 0, FoldKind::base, 20, 30, 69, 20}}), Rule::minimum_height) ==
          "component 1: minimum height: height 69.0 leaves 1.0 of the 70.0 mm wall above, < T = 2.0");
    // Nested: a step in front of V(1) as tall as V(1) minus less than T.
    CHECK(only(make_design(kBase, {{1, 0, FoldKind::base, 15, 70, 40, 30}, {2, 1, FoldKind::vertical, 10, 20, 39, 10}}),
               Rule::minimum_height) ==
          "component 2: minimum height: height 39.0 leaves 1.0 of the 40.0 mm wall above, < T = 2.0");
  }

  TEST_CASE("minimum width") {
    CHECK(only(make_design(kBase, {{1, 0, FoldKind::base, 20, 0.3, 20, 20}}), Rule::minimum_width) ==
          "component 1: minimum width: width 0.3 < nozzle = 0.4");
  }

  TEST_CASE("fold length: what is left of a fold between cut-outs is >= nozzle") {
    const std::string s = only(make_design(kBase, {{1, 0, FoldKind::base, 0.7, 30, 20, 20}}), Rule::fold_length);
    CHECK(s ==
          "base: fold length: the base fold keeps a hinge of 0.2 mm at x [0.0, 0.2] < nozzle = 0.4 (next to component "
          "1)");
    // Two children on V(1) leave 0.3 mm of its vertical fold between their cut-outs.
    const auto d = make_design(kBase, {{1, 0, FoldKind::base, 15, 70, 40, 30},
                                       {2, 1, FoldKind::vertical, 5, 20, 20, 10},
                                       {3, 1, FoldKind::vertical, 26.3, 20, 20, 10}});
    CHECK(only(d, Rule::fold_length).find("component 1: fold length: its vertical fold keeps a hinge of 0.3 mm") == 0);
  }

  TEST_CASE("connectivity: a child must reach its parent fold without severing it") {
    // Spans the whole vertical fold of its parent.
    CHECK(only(make_design(kBase, {{1, 0, FoldKind::base, 15, 70, 40, 30}, {2, 1, FoldKind::vertical, -1, 72, 20, 10}}),
               Rule::connectivity)
              .find("component 1: connectivity: its vertical fold [15.0, 85.0] is severed") == 0);
    // Entirely beside its parent: its horizontal... vertical patch stands on nothing.
    CHECK(
        only(make_design(kBase, {{1, 0, FoldKind::base, 15, 50, 40, 30}, {2, 1, FoldKind::horizontal, 60, 10, 10, 10}}),
             Rule::connectivity)
            .find(
                "component 2: connectivity: its vertical fold [75.0, 85.0] does not touch the patch it is hinged to") ==
        0);
  }

  TEST_CASE("no overlap: unrelated footprints keep a gap >= g") {
    CHECK(only(make_design(kBase, {{1, 0, FoldKind::base, 10, 30, 20, 20}, {2, 0, FoldKind::base, 40.3, 30, 20, 20}}),
               Rule::no_overlap) == "component 1: no overlap: flat footprint is 0.3 mm from component 2, < g = 0.5");
    CHECK(only(make_design(kBase, {{1, 0, FoldKind::base, 10, 30, 20, 20}, {2, 0, FoldKind::base, 30, 30, 20, 20}}),
               Rule::no_overlap)
              .find("flat footprint overlaps component 2") != std::string::npos);
    // A nested component of another branch reaching into a footprint counts too.
    CHECK(only(make_design(kBase, {{1, 0, FoldKind::base, 10, 60, 40, 30},
                                   {2, 1, FoldKind::horizontal, 5, 10, 5, 10},
                                   {3, 0, FoldKind::base, 80, 10, 10, 10},
                                   {4, 3, FoldKind::horizontal, -68, 70, 5, 5}}),
               Rule::no_overlap)
              .find("overlaps") != std::string::npos);
  }

  TEST_CASE("maximum size: card on the bed, components on the card") {
    PrintParams small;
    small.bed = {50, 50, 250};
    CHECK(only(make_design(kBase, {{1, 0, FoldKind::base, 20, 30, 20, 20}}, small), Rule::maximum_size) ==
          "base: maximum size: flat card 100.0 x 120.0 mm does not fit the bed 50.0 x 50.0 mm");
    CHECK(only(make_design(kBase, {{1, 0, FoldKind::base, 90, 20, 20, 20}}), Rule::maximum_size) ==
          "component 1: maximum size: x range [90.0, 110.0] leaves the base card [0.0, 100.0]");
  }

  TEST_CASE("sliver: no material strip thinner than the nozzle between unrelated cut-outs") {
    const auto d = make_design(kBase, {{1, 0, FoldKind::base, 10, 30, 40, 30},
                                       {3, 0, FoldKind::base, 45, 45, 30, 20},
                                       {2, 3, FoldKind::vertical, -3.8, 10, 15, 8}});
    CHECK(only(d, Rule::sliver) ==
          "component 1: sliver: the material between its cut-out and that of component 2 is 0.2 mm wide (1.2 apart "
          "minus 2 g), < nozzle = 0.4");
  }

  TEST_CASE("every violation is reported, not only the first") {
    const auto v =
        check(make_design(kBase, {{1, 0, FoldKind::base, 20, 0.3, 1.5, 20}, {2, 0, FoldKind::base, 60, 20, 20, 1}}));
    CHECK(v.size() == 3);
  }
}
