#include "popup90/base/output_set.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include <sys/stat.h>
#include <unistd.h>

#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"

namespace popup90 {

namespace fs = std::filesystem;

namespace {

// The longest file name the folder's file system takes (or will take: its nearest existing parent).
size_t name_max(const std::string& dir) {
  fs::path p = fs::absolute(dir);
  std::error_code ec;
  while (!p.empty() && !fs::exists(p, ec) && p != p.parent_path()) p = p.parent_path();
  const long n = pathconf(p.c_str(), _PC_NAME_MAX);
  return n > 0 ? static_cast<size_t>(n) : 255;
}

bool same_content(const std::string& a, const std::string& b) {
  std::error_code ec1, ec2;
  const auto sa = fs::file_size(a, ec1), sb = fs::file_size(b, ec2);
  return !ec1 && !ec2 && sa == sb && read_text_file(a) == read_text_file(b);
}

}  // namespace

OutputSet::OutputSet(std::string dir, std::vector<Input> inputs)
    : dir_(dir.empty() ? "." : std::move(dir)), inputs_(std::move(inputs)) {}

OutputSet::~OutputSet() {
  if (!staging_.empty()) {
    std::error_code ec;
    fs::remove_all(staging_, ec);  // also what tools wrote there
  }
  staging_dir_.reset();
  // The folders it made, deepest first, while they are still empty.
  for (auto it = created_.rbegin(); it != created_.rend(); ++it)
    if (!committed_) rmdir((*it)->path().c_str());
  for (auto& c : created_) c->release();
}

std::string OutputSet::final_path(const std::string& name) const {
  return dir_ == "." ? name : (fs::path(dir_) / name).string();  // "x.stl" as given, not "./x.stl"
}

void OutputSet::check(const std::string& name, const Planned& p) const {
  const std::string path = final_path(name);
  if (const size_t max = name_max(dir_); name.size() > max)
    throw Error(path + ": a file name of " + std::to_string(name.size()) +
                " bytes, more than the file system allows (" + std::to_string(max) + "): choose a shorter name");
  const std::string real = resolve_links(path);
  std::error_code ec;
  // A plain name in a folder still to be made is fine; anything else must be writable now.
  if (real != path || fs::exists(dir_, ec))
    if (const std::string why = destination_problem(path); !why.empty())
      throw Error(path + ": " + why + "; popup90 writes a file of that name there, so it stops");
  if (!file_exists(real)) return;
  for (const auto& in : inputs_) refuse_overwriting_input(path, in.path, in.role);
  if (p.guard) p.guard(path, read_text_file(real));
}

void OutputSet::plan(const std::string& name, Guard guard) { plan_merged(name, {}, std::move(guard)); }

void OutputSet::plan_merged(const std::string& name, Merge merge, Guard guard) {
  if (planned_.count(name))
    throw Error(final_path(name) + ": two of this command's outputs would have this name (choose another output name)");
  Planned p{std::move(guard), std::move(merge)};
  check(name, p);  // a refused output is not part of the set
  order_.push_back(name);
  planned_[name] = std::move(p);
}

void OutputSet::make_staging() {
  if (!staging_.empty()) return;
  // The folders to make, outermost first: each is removed again if nothing is committed.
  std::vector<fs::path> missing;
  std::error_code ec;
  for (fs::path p = dir_; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  ensure_directory(dir_);
  for (auto it = missing.rbegin(); it != missing.rend(); ++it)
    created_.push_back(std::make_unique<TrackedPath>(it->string(), true));
  remove_stale_temps(dir_);
  const std::string s = temp_name_in(dir_);
  if (mkdir(s.c_str(), 0700) != 0) throw Error(dir_ + ": cannot write in the output folder: " + std::strerror(errno));
  staging_ = s;
  staging_dir_ = std::make_unique<TrackedPath>(s, true);  // an interrupt empties and removes it
}

std::string OutputSet::scratch(const std::string& name) {
  make_staging();
  return (fs::path(staging_) / ("scratch." + name)).string();
}

std::string OutputSet::unstaged(const std::string& text) const {
  if (staging_.empty()) return text;
  std::string t = text;
  const std::string to = dir_ == "." ? "." : dir_;
  for (size_t at; (at = t.find(staging_)) != std::string::npos;) t.replace(at, staging_.size(), to);
  return t;
}

std::string OutputSet::staged(const std::string& name) {
  if (!planned_.count(name)) throw Error("internal: output " + name + " was not planned");
  make_staging();
  return (fs::path(staging_) / name).string();
}

std::vector<std::string> OutputSet::commit() {
  if (order_.empty()) return {};
  make_staging();  // the folder exists from here on (also when only merged outputs are left)
  const FolderLock lock(final_path(order_.front()));
  for (const auto& name : order_) check(name, planned_.at(name));
  for (const auto& name : order_)
    if (const Planned& p = planned_.at(name); p.merge) {
      const std::string real = resolve_links(final_path(name));
      const std::optional<std::string> old = file_exists(real) ? std::optional(read_text_file(real)) : std::nullopt;
      write_file_atomic(staged(name), p.merge(old));
    }
  // Everything that can fail first (copies onto other file systems), then only renames.
  std::vector<Replacement> moves;
  try {
    for (const auto& name : order_) {
      const std::string from = (fs::path(staging_) / name).string(), to = final_path(name);
      if (!file_exists(from) || same_content(from, to)) continue;  // not made (optional), or unchanged
      moves.push_back(prepare_replacement(from, to));
    }
  } catch (const Error&) {
    for (const auto& m : moves) abandon_replacement(m);
    throw;
  }
  std::vector<std::string> done;
  for (size_t i = 0; i < moves.size(); ++i) {
    const Replacement& m = moves[i];
    try {
      finish_replacement(m);
    } catch (const Error& e) {
      for (size_t j = i; j < moves.size(); ++j) abandon_replacement(moves[j]);
      std::string already;
      for (const auto& d : done) already += (already.empty() ? "" : ", ") + d;
      throw Error(std::string(e.what()) + (already.empty() ? "" : " (already replaced: " + already + ")"));
    }
    done.push_back(m.path);
  }
  committed_ = true;
  return done;
}

}  // namespace popup90
