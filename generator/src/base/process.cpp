#include "popup90/base/process.hpp"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "popup90/base/cleanup.hpp"
#include "popup90/base/error.hpp"

namespace popup90 {

namespace {

constexpr size_t kKeepOutput = 16u << 20;  // a tool that prints gigabytes keeps only its last 16 MiB

[[noreturn]] void exec_child(const std::vector<std::string>& argv, int out_fd, pid_t parent) {
  setpgid(0, 0);
  // Dies with popup90, even on SIGKILL; if popup90 is already gone, do not start at all.
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(127);
  // popup90's interrupt handler (cleanup.hpp) is not the child's: default (or still ignored, as
  // popup90 found it), then unblocked.
  for (int sig : kInterruptSignals) {
    struct sigaction now {};
    sigaction(sig, nullptr, &now);
    if (now.sa_handler != SIG_IGN) signal(sig, SIG_DFL);
  }
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  // In a process group of its own it is not in the terminal's foreground: reading the terminal
  // would stop it. Tools get no input.
  const int null_fd = open("/dev/null", O_RDONLY);
  if (null_fd >= 0) dup2(null_fd, 0);
  dup2(out_fd, 1);
  dup2(out_fd, 2);
  std::vector<char*> a;
  for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  execv(a[0], a.data());
  std::fprintf(stderr, "ERROR: cannot execute %s: %s\n", a[0], std::strerror(errno));
  _exit(127);
}

// Reads what is there now; false once the pipe is closed.
bool drain(int fd, std::string& out) {
  char buf[65536];
  for (;;) {
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n > 0) {
      out.append(buf, static_cast<size_t>(n));
      if (out.size() > 2 * kKeepOutput) out.erase(0, out.size() - kKeepOutput);
      continue;
    }
    if (n == 0) return false;
    if (errno == EINTR) continue;
    return errno == EAGAIN || errno == EWOULDBLOCK ? true : false;
  }
}

// Has the child exited? Leaves it a zombie (WNOWAIT), so its pid and group id stay ours.
bool exited(pid_t pid) {
  siginfo_t info{};
  return waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid;
}

}  // namespace

std::string timeout_text(const std::string& tool, double timeout) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", timeout);
  return tool + " did not finish within " + buf + " s and was stopped (--timeout SECONDS allows longer, 0 no limit)";
}

Captured capture(const std::vector<std::string>& argv, const std::function<void(const Captured&)>& on_tick,
                 double timeout) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw Error(std::string("cannot create a pipe: ") + std::strerror(errno));
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t parent = getpid();
  // Interrupts wait until the child is registered (and the child resets them before it unblocks).
  sigset_t block, old;
  sigemptyset(&block);
  for (int sig : kInterruptSignals) sigaddset(&block, sig);
  sigprocmask(SIG_BLOCK, &block, &old);
  const pid_t pid = fork();
  if (pid < 0) {
    sigprocmask(SIG_SETMASK, &old, nullptr);
    close(fds[0]);
    close(fds[1]);
    throw Error(std::string("cannot fork: ") + std::strerror(errno));
  }
  if (pid == 0) exec_child(argv, fds[1], parent);
  setpgid(pid, pid);  // also here: whichever runs first, the group exists before it is signalled
  const TrackedChild tracked(pid);
  sigprocmask(SIG_SETMASK, &old, nullptr);
  close(fds[1]);
  fcntl(fds[0], F_SETFL, fcntl(fds[0], F_GETFL) | O_NONBLOCK);
  Captured c;
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  bool open = true;
  double killed_at = -1;  // when SIGTERM was sent after the timeout
  for (;;) {
    if (open) {
      pollfd p{fds[0], POLLIN, 0};
      if (poll(&p, 1, 250) > 0) open = drain(fds[0], c.out);
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    c.seconds = elapsed();
    if (exited(pid)) {
      if (open) drain(fds[0], c.out);
      kill(-pid, SIGKILL);  // whatever it left running in its group (it may hold the pipe)
      break;
    }
    if (timeout > 0 && c.seconds > timeout && killed_at < 0) {
      c.timed_out = true;
      killed_at = c.seconds;
      kill(-pid, SIGTERM);
    } else if (killed_at >= 0 && c.seconds > killed_at + 2) {
      kill(-pid, SIGKILL);
    }
    if (on_tick) on_tick(c);
  }
  close(fds[0]);
  int st = 0;
  while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {}
  c.seconds = elapsed();
  c.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
  if (c.out.size() > kKeepOutput) c.out.erase(0, c.out.size() - kKeepOutput);
  return c;
}

std::string search_path(const std::string& exe) {
  const char* p = std::getenv("PATH");
  std::stringstream ss(p ? p : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    const std::string cand = (dir.empty() ? "." : dir) + "/" + exe;
    if (access(cand.c_str(), X_OK) == 0) return cand;
  }
  return "";
}

}  // namespace popup90
