#include "terminal.hpp"

#include <cstdio>

#include <unistd.h>

#include "commands.hpp"

namespace popup90::cli {

TerminalProgress::TerminalProgress(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}

TerminalProgress::~TerminalProgress() { finish(); }

void TerminalProgress::say(const std::string& line) {
  if (quiet_) return;
  if (drawn_) std::fprintf(stderr, "\r\033[K");
  drawn_ = false;
  std::fprintf(stderr, "popup90: %s\n", terminal_text(line).c_str());
}

void TerminalProgress::status(const std::string& what, size_t done, size_t total) {
  if (quiet_ || !tty_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!running_) start_ = now, running_ = true;
  const double s = std::chrono::duration<double>(now - start_).count();
  std::string line = "  " + what;
  if (line.size() > 70) line = line.substr(0, 67) + "...";
  char tail[96];
  if (total > 0 && done > 0 && done <= total)
    std::snprintf(tail, sizeof tail, "  %3.0f %%  %.1f s, ETA %.1f s", 100.0 * done / total, s,
                  s * static_cast<double>(total - done) / done);
  else if (total > 0)
    std::snprintf(tail, sizeof tail, "  %3.0f %%  %.1f s", 0.0, s);
  else
    std::snprintf(tail, sizeof tail, "  %.1f s", s);
  std::fprintf(stderr, "\r\033[K%s%s", terminal_text(line).c_str(), tail);
  drawn_ = true;
}

void TerminalProgress::finish() {
  if (drawn_) std::fprintf(stderr, "\r\033[K");
  drawn_ = running_ = false;
}

}  // namespace popup90::cli
