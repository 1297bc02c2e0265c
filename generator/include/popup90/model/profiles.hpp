// Named print-parameter sets a maker found for a printer and filament ("eTPU-95A@0.4mm"), kept in
// a file the user owns, and their OpenSCAD form: the parameter sets beside a generated .scad that
// the Customizer offers in its dropdown (`openscad -p NAME.json -P SET`).
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "popup90/model/design.hpp"

namespace popup90 {

struct Profile {
  std::string name;
  std::map<std::string, double> values;  // only what the maker set; keys among print_param_names()
  std::string summary() const;           // "T 2.4, g_f 0.3"
};

// $POPUP90_PROFILES, else $XDG_CONFIG_HOME/popup90/profiles.json, else ~/.config/popup90/profiles.json.
std::string profiles_path();
// Every profile in the file (none when it does not exist); Error naming the file and the JSON
// path of anything malformed.
std::vector<Profile> load_profiles(const std::string& path = profiles_path());
// The profile called `name`; Error listing the saved ones if there is none.
Profile find_profile(const std::string& name, const std::string& path = profiles_path());
// Adds the profile or updates the values it names (others kept); returns the stored profile.
// The file is rewritten atomically, keeping the other profiles.
Profile save_profile(const Profile& p, const std::string& path = profiles_path());
// Removes it; Error if there is no such profile.
void delete_profile(const std::string& name, const std::string& path = profiles_path());
// Error unless `name` can name a profile (1-64 printable characters, no quotes or slashes, not
// "design", the parameter set of the design's own values).
void check_profile_name(const std::string& name);

// The profile's values into -D style overrides, where -D did not set them already (-D wins).
void apply_profile(const Profile& p, std::map<std::string, double>& overrides);

// The OpenSCAD parameter sets file (fileFormatVersion 1: every value a string) made from `old`,
// the file at its place (nullopt: none): sets the user saved there from the Customizer are kept,
// those popup90 wrote before (listed under "popup90-sets") are replaced by `sets`; only the keys
// in `keys` are written. Error, as check_parameter_sets_file, for an `old` popup90 did not write.
std::string parameter_sets_text(const std::optional<std::string>& old, const std::string& path,
                                const std::vector<Profile>& sets, const std::vector<std::string>& keys, bool force);
// Refuses (Error saying why) a file at a parameter sets file's place that is not one popup90
// wrote (a design named NAME.json, someone's settings), unless `force`.
void check_parameter_sets_file(const std::string& path, const std::string& text, bool force);

// The saved profiles for the parameter sets beside a generated file: none, with `warning` set,
// when the profiles file cannot be read (broken, or no HOME): that must not stop a generate.
std::vector<Profile> profiles_for_parameter_sets(std::string* warning);

}  // namespace popup90
