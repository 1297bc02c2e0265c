#include "popup90/base/files.hpp"

#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "popup90/base/cleanup.hpp"
#include "popup90/base/error.hpp"

namespace popup90 {

namespace fs = std::filesystem;

namespace {

std::string what_is(const struct stat& st) {
  if (S_ISDIR(st.st_mode)) return "is a folder, not a file";
  if (S_ISFIFO(st.st_mode)) return "is a FIFO (named pipe), not a file";
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "is a device, not a file";
  if (S_ISSOCK(st.st_mode)) return "is a socket, not a file";
  return "is not a regular file";
}

std::string errno_text(int e) { return std::strerror(e); }

// Writes all of `data` to fd; false on an error (errno set).
bool write_all(int fd, const char* data, size_t n) {
  while (n > 0) {
    const ssize_t w = write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += w, n -= static_cast<size_t>(w);
  }
  return true;
}

}  // namespace

std::string file_problem(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) == 0) return S_ISREG(st.st_mode) ? "" : what_is(st);
  const int e = errno;
  if (e == ELOOP) return "is a symbolic link loop";
  if (e == ENOENT) {
    struct stat l {};
    if (lstat(path.c_str(), &l) == 0 && S_ISLNK(l.st_mode)) {
      std::error_code ec;
      return "is a symbolic link to a missing file (" + fs::read_symlink(path, ec).string() + ")";
    }
    return "no such file";
  }
  if (e == EACCES) return "cannot be read: permission denied";
  if (e == ENOTDIR) return "no such file (a part of the path is not a folder)";
  return "cannot be read: " + errno_text(e);
}

std::string read_text_file(const std::string& path, size_t max_bytes) {
  if (const std::string why = file_problem(path); !why.empty()) throw Error(path + ": " + why);
  // O_NONBLOCK: if the file was swapped for a FIFO since, open must not wait for a writer.
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw Error(path + ": cannot read: " + errno_text(errno));
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    close(fd);
    throw Error(path + ": " + what_is(st));
  }
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    close(fd);
    throw Error(path + ": " + std::to_string(st.st_size) + " bytes, more than the " + std::to_string(max_bytes) +
                " popup90 reads for this kind of file");
  }
  std::string out;
  out.reserve(static_cast<size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      close(fd);
      throw Error(path + ": cannot read: " + errno_text(e));
    }
    if (n == 0) break;
    out.append(buf, static_cast<size_t>(n));
    if (out.size() > max_bytes) {
      close(fd);
      throw Error(path + ": more than " + std::to_string(max_bytes) + " bytes, more than popup90 reads for this file");
    }
  }
  close(fd);
  return out;
}

bool file_exists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat x {
  }, y{};
  return stat(a.c_str(), &x) == 0 && stat(b.c_str(), &y) == 0 && x.st_dev == y.st_dev && x.st_ino == y.st_ino;
}

void refuse_overwriting_input(const std::string& path, const std::string& input, const std::string& role) {
  if (!input.empty() && same_file(path, input))
    throw Error(path + ": is " + role + " (" + input +
                "); popup90 never writes over its input: choose another output folder or name");
}

std::string resolve_links(const std::string& path) {
  fs::path p(path);
  for (int hops = 0;; ++hops) {
    struct stat l {};
    if (lstat(p.c_str(), &l) != 0 || !S_ISLNK(l.st_mode)) return p.string();
    if (hops == 40) throw Error(path + ": is a symbolic link loop");
    std::error_code ec;
    const fs::path to = fs::read_symlink(p, ec);
    if (ec) throw Error(path + ": cannot read the symbolic link: " + ec.message());
    p = to.is_absolute() ? to : (p.parent_path() / to);
  }
}

std::string folder_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

void ensure_directory(const std::string& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  struct stat l {};
  if (lstat(dir.c_str(), &l) == 0 && S_ISLNK(l.st_mode) && !fs::exists(dir, ec))
    throw Error(dir + ": is a symbolic link to a missing folder (" + fs::read_symlink(dir, ec).string() + ")");
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw Error(dir + ": cannot create the output folder: " + (ec ? ec.message() : "a file is in the way"));
}

namespace {
// The host in temporary names: a folder shared over the network or with a container must not see
// another machine's live files as stale (their pids mean nothing here).
const std::string& host_tag() {
  static const std::string tag = [] {
    char h[64] = {};
    gethostname(h, sizeof h - 1);
    std::string t;
    for (const char* c = h; *c && t.size() < 24; ++c) t += std::isalnum(static_cast<unsigned char>(*c)) ? *c : '_';
    return t.empty() ? std::string("host") : t;
  }();
  return tag;
}

// Writes `content` to the new file `tmp` (complete and on disk), or Error naming `path`.
void write_new(const std::string& tmp, const std::string& content, const std::string& path) {
  const int fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throw Error(path + ": cannot write: " + errno_text(errno));
  if (!write_all(fd, content.data(), content.size()) || fsync(fd) != 0) {
    const int e = errno;
    close(fd);
    unlink(tmp.c_str());
    throw Error(path + ": cannot write: " + errno_text(e) + (e == ENOSPC ? " (disk full)" : ""));
  }
  close(fd);
}

// Signals wait while a hard-linked file is rewritten in place (a handler must not find it half written).
class InterruptsHeld {
 public:
  InterruptsHeld() {
    sigset_t s;
    sigemptyset(&s);
    for (int sig : kInterruptSignals) sigaddset(&s, sig);
    sigprocmask(SIG_BLOCK, &s, &old_);
  }
  ~InterruptsHeld() { sigprocmask(SIG_SETMASK, &old_, nullptr); }

 private:
  sigset_t old_;
};
}  // namespace

std::string temp_name_in(const std::string& dir) {
  static std::atomic<unsigned> counter{0};
  return (fs::path(dir) /
          (".popup90-" + host_tag() + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + ".tmp"))
      .string();
}

void remove_stale_temps(const std::string& dir) {
  const std::string prefix = ".popup90-" + host_tag() + "-";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.compare(0, prefix.size(), prefix) != 0) continue;  // not ours, or another host's
    long pid = 0;
    unsigned k = 0;
    int used = 0;
    if (std::sscanf(n.c_str() + prefix.size(), "%ld-%u.tmp%n", &pid, &k, &used) != 2 ||
        prefix.size() + static_cast<size_t>(used) != n.size())
      continue;
    if (pid <= 0 || pid == getpid() || kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    fs::remove_all(it->path(), rm);  // a popup90 that was killed (SIGKILL) left it
  }
}

std::string destination_problem(const std::string& path) {
  const std::string real = resolve_links(path);
  struct stat st {};
  if (stat(real.c_str(), &st) == 0) return S_ISREG(st.st_mode) ? "" : what_is(st);
  const std::string dir = folder_of(real);
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    return real == path ? "its folder does not exist" : "is a symbolic link into a missing folder (" + real + ")";
  if (access(dir.c_str(), W_OK) != 0) return "its folder " + dir + " cannot be written: " + errno_text(errno);
  return "";
}

Replacement prepare_replacement(const std::string& tmp, const std::string& path) {
  Replacement r{tmp, resolve_links(path), path};
  struct stat st {};
  const bool exists = stat(r.real.c_str(), &st) == 0;
  if (exists && !S_ISREG(st.st_mode)) throw Error(path + ": " + what_is(st) + "; not replacing it");
  r.in_place = exists && st.st_nlink > 1;
  struct stat t {
  }, d{};
  if (!r.in_place && stat(tmp.c_str(), &t) == 0 && stat(folder_of(r.real).c_str(), &d) == 0 && t.st_dev != d.st_dev) {
    // A link to another file system: the complete copy goes there first (rename cannot cross).
    r.tmp = temp_name_in(folder_of(r.real));
    r.copied = true;
    write_new(r.tmp, read_text_file(tmp), path);
  }
  if (exists) chmod(r.tmp.c_str(), st.st_mode & 07777);
  return r;
}

void finish_replacement(const Replacement& r) {
  if (!r.in_place) {
    if (std::rename(r.tmp.c_str(), r.real.c_str()) != 0) throw Error(r.path + ": cannot write: " + errno_text(errno));
    return;
  }
  // A hard-linked file is rewritten in place, so every name sees the change.
  const std::string content = read_text_file(r.tmp);
  const InterruptsHeld held;
  const int fd = open(r.real.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0 || !write_all(fd, content.data(), content.size()) || fsync(fd) != 0) {
    const int e = errno;
    if (fd >= 0) close(fd);
    // Kept under a name no cleanup removes, for the maker to take.
    const std::string kept = r.real + ".new";
    std::error_code ec;
    fs::copy_file(r.tmp, kept, fs::copy_options::overwrite_existing, ec);
    throw Error(r.path + ": cannot write: " + errno_text(e) +
                (ec ? "" : " (its complete new text is in " + kept + ")"));
  }
  close(fd);
  unlink(r.tmp.c_str());
}

void abandon_replacement(const Replacement& r) {
  if (r.copied) unlink(r.tmp.c_str());
}

void replace_with(const std::string& tmp, const std::string& path) {
  Replacement r;
  try {
    r = prepare_replacement(tmp, path);
    finish_replacement(r);
  } catch (const Error&) {
    abandon_replacement(r);
    unlink(tmp.c_str());
    throw;
  }
  if (r.copied || r.in_place) unlink(tmp.c_str());
}

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string real = resolve_links(path);
  struct stat st {};
  if (stat(real.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw Error(path + ": " + what_is(st) + "; not replacing it");
  TrackedPath tmp(temp_name_in(folder_of(real)));
  write_new(tmp.path(), content, path);
  replace_with(tmp.path(), real);
  tmp.release();
}

namespace {
// Folders this process holds locked, and how often (flock does not nest across descriptors).
std::map<std::pair<unsigned long long, unsigned long long>, int>& held() {
  static std::map<std::pair<unsigned long long, unsigned long long>, int> h;
  return h;
}
}  // namespace

FolderLock::FolderLock(const std::string& path, double seconds) {
  const std::string dir = folder_of(resolve_links(path));
  const int fd = open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0 && errno == ENOENT) return;  // no folder: nothing in it to change under our feet
  if (fd < 0) throw Error(dir + ": cannot open the folder to lock it: " + errno_text(errno));
  struct stat st {};
  fstat(fd, &st);
  key_[0] = st.st_dev, key_[1] = st.st_ino;
  if (held()[{key_[0], key_[1]}]++ > 0) {
    close(fd);  // already ours
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (errno != EWOULDBLOCK && errno != EINTR) break;  // no locks on this file system: go on unlocked
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) {
      close(fd);
      held().erase({key_[0], key_[1]});
      throw Error(path + ": another popup90 has kept its folder locked for " + fmt_short(seconds) + " s; try again");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  fd_ = fd;
}

FolderLock::~FolderLock() {
  if (key_[0] == 0 && key_[1] == 0) return;  // nothing was locked
  auto it = held().find({key_[0], key_[1]});
  if (it != held().end() && --it->second == 0) held().erase(it);
  if (fd_ >= 0) close(fd_);  // releases the lock
}

}  // namespace popup90
