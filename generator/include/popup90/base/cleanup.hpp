// What an interrupted popup90 leaves behind: nothing. Temporary files and child process groups
// are registered here while they exist; on SIGINT, SIGTERM, SIGHUP or SIGPIPE a handler stops the children
// (their whole process groups) and removes the files, then lets the signal end popup90 as usual.
// (SIGKILL cannot be caught: children die with popup90 by PR_SET_PDEATHSIG, and the next popup90
// writing to the folder removes temporary files whose process is gone, see files.hpp.)
#pragma once
#include <csignal>
#include <string>

#include <sys/types.h>

namespace popup90 {

// The signals popup90 cleans up after (SIGPIPE: its output went to a pipe that closed).
inline constexpr int kInterruptSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};

// Installs the handler (main() calls it once; tests need not).
void install_interrupt_cleanup();

// A path removed when popup90 is interrupted, and when the object goes out of scope unless
// release()d. A directory (a flat staging folder) is emptied and removed on an interrupt, after
// the files; on scope exit only removed when empty (its owner empties it).
class TrackedPath {
 public:
  explicit TrackedPath(std::string path, bool directory = false);
  ~TrackedPath();
  TrackedPath(const TrackedPath&) = delete;
  TrackedPath& operator=(const TrackedPath&) = delete;
  const std::string& path() const { return path_; }
  void release();  // keep the file (it was renamed into place or handed on)

 private:
  std::string path_;
  bool directory_;
  int slot_;
};

// A child process group stopped (SIGTERM) when popup90 is interrupted; unregistered on scope exit.
class TrackedChild {
 public:
  explicit TrackedChild(pid_t pgid);
  ~TrackedChild();
  TrackedChild(const TrackedChild&) = delete;
  TrackedChild& operator=(const TrackedChild&) = delete;

 private:
  int slot_;
};

}  // namespace popup90
