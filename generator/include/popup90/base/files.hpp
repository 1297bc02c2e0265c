// File helpers. popup90 reads only regular files, and replaces a file only through a complete
// temporary copy beside it and a rename: a reader sees the old file or the new one, never a part.
// Links are followed (the real file is replaced, the link stays), a hard-linked file is rewritten
// in place so all its names see the change, and a replaced file keeps its permissions.
#pragma once
#include <cstddef>
#include <string>

namespace popup90 {

// Reads more than this only when asked: a design or profile of gigabytes is a mistake.
constexpr size_t kMaxFileBytes = size_t(1) << 30;

// "" when `path` names a regular file (links followed), else what it is instead, for messages:
// "no such file", "is a folder, not a file", "is a FIFO (named pipe), not a file", "is a device,
// not a file", "is a symbolic link loop", "is a symbolic link to a missing file (T)", ...
std::string file_problem(const std::string& path);
// Reads a regular file; Error "PATH: <file_problem>" or "PATH: N bytes, more than ... " otherwise.
std::string read_text_file(const std::string& path, size_t max_bytes = kMaxFileBytes);
bool file_exists(const std::string& path);                   // anything at the path, links followed
bool same_file(const std::string& a, const std::string& b);  // one file (device and inode), both existing

// Error "PATH: is ROLE (INPUT); popup90 never writes over its input" when `path` is the file
// `input` (same device and inode: a hard link or a symbolic link to it counts).
void refuse_overwriting_input(const std::string& path, const std::string& input, const std::string& role);

// The file a path names with every symbolic link followed (a dangling link names its target);
// Error on a loop.
std::string resolve_links(const std::string& path);
// The folder holding `path` ("." for a bare name).
std::string folder_of(const std::string& path);

void write_file_atomic(const std::string& path, const std::string& content);
void ensure_directory(const std::string& dir);  // mkdir -p, Error if impossible

// Puts the complete file `tmp` in the place of `path`, as write_file_atomic does (links followed,
// permissions kept, hard links rewritten in place); `tmp` is gone afterwards.
void replace_with(const std::string& tmp, const std::string& path);

// replace_with in two steps, so that a set of files is replaced all or none: prepare does all
// that can fail (a copy onto the link target's file system, the permissions), finish only renames
// (or rewrites a hard-linked file in place), abandon removes a prepared copy.
struct Replacement {
  std::string tmp, real, path;  // the complete new file, the real file it replaces, the name given
  bool in_place = false, copied = false;
};
Replacement prepare_replacement(const std::string& tmp, const std::string& path);
void finish_replacement(const Replacement& r);
void abandon_replacement(const Replacement& r);
// "" when a file can be written at `path` (links followed), else why not: a folder or FIFO in
// the way, a link into a missing folder, a folder that cannot be written.
std::string destination_problem(const std::string& path);

// A fresh name for a temporary file or folder in `dir`: DIR/.popup90-HOST-PID-N.tmp. Unique per
// process; those of processes of this host that no longer run are removed by remove_stale_temps.
std::string temp_name_in(const std::string& dir);
void remove_stale_temps(const std::string& dir);

// The folder holding `path` locked (flock) against other popup90 processes, for a
// read-modify-write of a file in it (an edit of a design, a profile, an output set's commit).
// Waits up to `seconds` for another holder, then Error. Nested locks in one process are free.
class FolderLock {
 public:
  explicit FolderLock(const std::string& path, double seconds = 60);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
  unsigned long long key_[2] = {0, 0};
};

}  // namespace popup90
