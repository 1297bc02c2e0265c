#include "popup90/base/cleanup.hpp"

#include <atomic>
#include <climits>
#include <cstdio>
#include <cstring>

#include <fcntl.h>
#include <signal.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "popup90/base/error.hpp"

// The record getdents64(2) fills in (glibc 2.36 declares no type for it).
struct linux_dirent64 {
  ino64_t d_ino;
  off64_t d_off;
  unsigned short d_reclen;
  unsigned char d_type;
  char d_name[];
};

namespace popup90 {

namespace {

// A fixed table, so the handler touches no allocator and no lock (async-signal-safe).
enum Kind : int { kFree = 0, kClaimed, kFile, kDirectory, kChild };
struct Slot {
  std::atomic<int> kind{kFree};
  pid_t pgid = 0;
  char path[PATH_MAX] = {};
};
constexpr int kSlots = 256;
Slot slots[kSlots];

int claim() {
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (slots[i].kind.compare_exchange_strong(expected, kClaimed)) return i;
  }
  return -1;  // full: the object still cleans up on scope exit, only not on a signal
}

void release_slot(int i) {
  if (i >= 0) slots[i].kind.store(kFree);
}

// Empties a flat folder (a staging folder: what tools wrote there too) with system calls only.
void empty_folder(const char* path) {
  const int fd = open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  alignas(8) char buf[4096];
  for (;;) {
    const long n = syscall(SYS_getdents64, fd, buf, sizeof buf);
    if (n <= 0) break;
    for (long at = 0; at < n;) {
      const auto* e = reinterpret_cast<const linux_dirent64*>(buf + at);
      const char* name = e->d_name;
      if (!(name[0] == '.' && (name[1] == 0 || (name[1] == '.' && name[2] == 0)))) unlinkat(fd, name, 0);
      at += e->d_reclen;
    }
  }
  close(fd);
}

void on_signal(int sig) {
  for (auto& s : slots)
    if (s.kind.load() == kChild) kill(-s.pgid, SIGTERM);
  for (auto& s : slots)
    if (s.kind.load() == kFile) unlink(s.path);
  // Folders last, newest first (a staging folder inside the output folders it made), twice
  // over in case slots were reused out of order.
  for (int pass = 0; pass < 2; ++pass)
    for (int i = kSlots - 1; i >= 0; --i)
      if (slots[i].kind.load() == kDirectory) {
        empty_folder(slots[i].path);
        rmdir(slots[i].path);
      }
  signal(sig, SIG_DFL);
  raise(sig);
}

}  // namespace

void install_interrupt_cleanup() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (int s : kInterruptSignals) sigaddset(&sa.sa_mask, s);
  for (int s : kInterruptSignals) {
    // A signal ignored from the start (nohup, a background job) stays ignored, for the tools too.
    struct sigaction old {};
    sigaction(s, nullptr, &old);
    if (old.sa_handler != SIG_IGN) sigaction(s, &sa, nullptr);
  }
}

TrackedPath::TrackedPath(std::string path, bool directory)
    : path_(std::move(path)), directory_(directory), slot_(claim()) {
  if (slot_ < 0) return;
  if (path_.size() >= PATH_MAX) {
    release_slot(slot_);
    slot_ = -1;
    return;
  }
  std::memcpy(slots[slot_].path, path_.c_str(), path_.size() + 1);
  slots[slot_].kind.store(directory ? kDirectory : kFile);
}

TrackedPath::~TrackedPath() {
  if (!path_.empty()) (directory_ ? rmdir : unlink)(path_.c_str());
  release_slot(slot_);
}

void TrackedPath::release() {
  release_slot(slot_);
  slot_ = -1;
  path_.clear();
}

TrackedChild::TrackedChild(pid_t pgid) : slot_(claim()) {
  if (slot_ < 0) return;
  slots[slot_].pgid = pgid;
  slots[slot_].kind.store(kChild);
}

TrackedChild::~TrackedChild() { release_slot(slot_); }

}  // namespace popup90
