// The files one command writes into one folder, committed all together or not at all.
//
// Each output is planned first: plan() refuses at once what the commit would refuse (a folder or
// a FIFO in the way, the command's own input, a name longer than the file system allows, a file
// its guard protects), so a refusal comes before any work and writes nothing. Outputs are then
// written into a private staging folder inside the output folder (DIR/.popup90-PID-N.tmp/, with
// their final names, so a staged .scad finds its staged library and target), and commit() moves
// them into place under the folder's lock, checking every guard again first. An output set that
// is never committed (an error, a refusal) removes its staging folder and leaves the old outputs
// as they were; so does an interrupt (cleanup.hpp).
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "popup90/base/cleanup.hpp"

namespace popup90 {

class OutputSet {
 public:
  // Called with the path and text of the file at an output's place, if there is one: throws
  // Error to refuse replacing it (an edited .scad, a JSON file that is not popup90's).
  using Guard = std::function<void(const std::string& path, const std::string& text)>;
  // Makes the text of a merged output from the text at its place (nullopt: no file there).
  using Merge = std::function<std::string(const std::optional<std::string>& old)>;
  struct Input {
    std::string path, role;  // "the design file", "the target mesh", ...
  };

  OutputSet(std::string dir, std::vector<Input> inputs);
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // DIR/NAME will be written: Error now if it cannot or must not be (also when another output of
  // the set has that name).
  void plan(const std::string& name, Guard guard = {});
  // DIR/NAME is made at commit from the file there (under the folder's lock).
  void plan_merged(const std::string& name, Merge merge, Guard guard = {});
  // Where to write a planned output now (creates the folder and the staging folder).
  std::string staged(const std::string& name);
  // A scratch file in the staging folder, never committed (a tool's raw output).
  std::string scratch(const std::string& name);
  std::string final_path(const std::string& name) const;
  // `text` (an error message) with staged paths named as their final paths.
  std::string unstaged(const std::string& text) const;
  const std::string& dir() const { return dir_; }

  // Moves every staged output into place (unchanged files are left alone, keeping their time);
  // returns the final paths of the files it changed. Error, with nothing replaced, when a guard
  // refuses now or a destination cannot be written.
  std::vector<std::string> commit();

 private:
  struct Planned {
    Guard guard;
    Merge merge;
  };
  void check(const std::string& name, const Planned& p) const;
  void make_staging();
  std::string dir_;
  std::vector<Input> inputs_;
  std::vector<std::string> order_;
  std::map<std::string, Planned> planned_;
  std::string staging_;
  std::unique_ptr<TrackedPath> staging_dir_;
  std::vector<std::unique_ptr<TrackedPath>> created_;  // folders it made for the outputs
  bool committed_ = false;
};

}  // namespace popup90
