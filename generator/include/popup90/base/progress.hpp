// Progress of long work (building, rendering, tools): the library says what it is doing through
// this interface and the app shows it (app/terminal.cpp: a status line with percentage, elapsed
// time and ETA on a terminal, nothing in a pipe). Library code writes nothing to the terminal.
#pragma once
#include <cstddef>
#include <string>

namespace popup90 {

class Progress {
 public:
  virtual ~Progress() = default;
  // A step worth keeping on screen: "rendering bunny.scad (print) with openscad 2021.01 (CGAL)".
  virtual void say(const std::string& line) = 0;
  // What is going on now, replacing the previous status: `done` of `total` units when known
  // (total 0: unknown, e.g. an external tool's latest output line).
  virtual void status(const std::string& what, size_t done = 0, size_t total = 0) = 0;
  // The work the status described is over: the status line goes away.
  virtual void finish() = 0;
};

// A Progress that shows nothing (tests, --quiet); also what a null Progress* stands for.
Progress& silent();
inline Progress& or_silent(Progress* p) { return p ? *p : silent(); }

}  // namespace popup90
