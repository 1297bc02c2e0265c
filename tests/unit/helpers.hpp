// Small builders for designs in tests.
#pragma once
#include <string>
#include <vector>

#include "popup90/model/design.hpp"

namespace popup90::test {

inline Design make_design(Base base, std::vector<Component> comps, PrintParams p = {}) {
  Design d;
  d.name = "test";
  d.base = base;
  d.print = p;
  d.components = std::move(comps);
  d.source_path = "test.popup.json";
  return d;
}

// The tree example: vertical and horizontal children, two levels, one overhang.
inline Design tree_design() {
  return make_design({100, 70, 50}, {{1, 0, FoldKind::base, 15, 70, 40, 30},
                                     {2, 1, FoldKind::vertical, 10, 20, 20, 10},
                                     {3, 1, FoldKind::horizontal, 60, 20, 15, 15},
                                     {4, 2, FoldKind::horizontal, 4, 12, 8, 6}});
}

inline std::string examples_dir() { return POPUP90_SOURCE_DIR "/examples"; }

}  // namespace popup90::test
