// PNG previews through the openscad CLI (under xvfb-run when there is no display): the pop-up at
// 90° with the target ghosted, at 135°, the flat print, and on request a frame sequence of the fold.
#pragma once
#include <string>
#include <vector>

#include "popup90/base/process.hpp"
#include "popup90/base/progress.hpp"

namespace popup90 {

struct PreviewOptions {
  std::string openscad;                  // explicit binary, or "" for PATH
  int frames = 0;                        // > 1: also NAME.fold_000.png ... from 180° to 90°
  Progress* progress = nullptr;          // told which picture is drawn
  double timeout = kDefaultToolTimeout;  // seconds per picture (0: no limit)
};

// One PNG of `scad` (1200 x 900, the whole model in view), drawn in preview mode with `args`
// (camera, -D ...) before the file; written atomically. Error with openscad's output on failure.
void preview_png(const std::string& scad, const std::string& png, const std::vector<std::string>& args,
                 const std::string& openscad = "", double timeout = kDefaultToolTimeout);

// `scad`: the generated NAME.scad; `stl`: its print STL beside it. Returns the PNGs written.
std::vector<std::string> write_previews(const std::string& scad, const std::string& stl, const PreviewOptions& o);

}  // namespace popup90
