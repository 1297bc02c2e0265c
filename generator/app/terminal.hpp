// The terminal side of Progress (base/progress.hpp): the one place popup90 draws a status line.
#pragma once
#include <chrono>
#include <string>

#include "popup90/base/progress.hpp"

namespace popup90::cli {

// On a terminal: "  native: trimming V(3)  42 %  1.3 s, ETA 1.8 s" redrawn in place, and steps
// as "popup90: ..." lines; not on a terminal (a pipe, a log): the steps only. `quiet`: nothing.
class TerminalProgress : public Progress {
 public:
  explicit TerminalProgress(bool quiet = false);
  ~TerminalProgress() override;
  void say(const std::string& line) override;
  void status(const std::string& what, size_t done, size_t total) override;
  void finish() override;

 private:
  bool quiet_, tty_, drawn_ = false, running_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace popup90::cli
