#include "popup90/model/profiles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"
#include "popup90/base/json_reader.hpp"

namespace popup90 {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Profiles and parameter sets are small: bounded like designs, duplicate keys refused.
json parse_json_file(const std::string& path) {
  JsonLimits limits;
  limits.depth = 8;
  return parse_json_strict(read_text_file(path, 16u << 20), path, limits);
}

void check_value(const std::string& where, const std::string& key, double v) {
  if (std::find(print_param_names().begin(), print_param_names().end(), key) == print_param_names().end())
    throw Error(where + ": unknown print parameter " + quote_text(key) + " (a profile sets T, T_f, g, g_f, nozzle)");
  if (const std::string why = print_value_problem(key, v); !why.empty()) throw Error(where + ": " + key + ": " + why);
}

// A profile's values over popup90's defaults must make a print: T_f below T.
void check_applied(const std::string& where, const std::map<std::string, double>& values) {
  PrintParams applied;
  set_print_values(applied, values);
  if (applied.T_f >= applied.T)
    throw Error(where + ": T_f = " + fmt_exact(applied.T_f) + " must be less than T = " + fmt_exact(applied.T) +
                (values.count("T") ? "" : " (popup90's default)"));
}

std::vector<Profile> profiles_of(const json& j, const std::string& path) {
  if (!j.is_object() || !j.contains("profiles") || !j["profiles"].is_object())
    throw Error(path + ": expected {\"profiles\": {NAME: {\"T\": ..., ...}}}");
  for (const auto& [k, v] : j.items())
    if (k != "profiles") throw Error(path + ": unknown key " + quote_text(k) + " (expected only \"profiles\")");
  std::vector<Profile> out;
  for (const auto& [name, values] : j["profiles"].items()) {
    try {
      check_profile_name(name);
    } catch (const Error& e) {
      throw Error(path + ": profiles." + quote_text(name, 64) + ": " + e.what());
    }
    const std::string where = path + ": profiles." + name;
    if (!values.is_object()) throw Error(where + ": expected an object of print parameters");
    Profile p{name, {}};
    for (const auto& [key, v] : values.items()) {
      if (!v.is_number()) throw Error(where + "." + key + ": expected a number (mm)");
      check_value(where, key, v.get<double>());
      p.values[key] = v.get<double>();
    }
    check_applied(where, p.values);
    out.push_back(std::move(p));
  }
  return out;
}

void store(const std::vector<Profile>& all, const std::string& path) {
  json j = {{"profiles", json::object()}};
  for (const auto& p : all) {
    json v = json::object();
    for (const auto& [k, x] : p.values) v[k] = x;
    j["profiles"][p.name] = v;
  }
  write_file_atomic(path, j.dump(2) + "\n");
}

}  // namespace

std::string Profile::summary() const {
  std::string s;
  for (const auto& k : print_param_names())
    if (auto it = values.find(k); it != values.end()) s += (s.empty() ? "" : ", ") + k + " " + fmt_exact(it->second);
  return s;
}

std::string profiles_path() {
  if (const char* p = std::getenv("POPUP90_PROFILES"); p && *p) return p;
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x)
    return (fs::path(x) / "popup90" / "profiles.json").string();
  const char* home = std::getenv("HOME");
  if (!home || !*home) throw Error("profiles: neither XDG_CONFIG_HOME nor HOME is set; set POPUP90_PROFILES to a file");
  return (fs::path(home) / ".config" / "popup90" / "profiles.json").string();
}

void check_profile_name(const std::string& name) {
  if (name.empty() || name.size() > 64) throw Error("a profile name has 1 to 64 characters");
  if (name == "design")
    throw Error(
        "\"design\" names the design's own values among the Customizer's parameter sets; choose another profile name");
  for (unsigned char c : name)
    if (c < 0x20 || c == 0x7f || c == '"' || c == '\\' || c == '/')
      throw Error("profile name " + quote_text(name, 64) + ": no control characters, quotes or slashes");
}

std::vector<Profile> load_profiles(const std::string& path) {
  if (!file_exists(path)) {  // none yet (also behind a link to where it will be); else say why not
    const std::string why = file_problem(path);
    if (why == "no such file" || why.rfind("is a symbolic link to a missing file", 0) == 0) return {};
  }
  return profiles_of(parse_json_file(path), path);
}

std::vector<Profile> profiles_for_parameter_sets(std::string* warning) {
  try {
    return load_profiles();
  } catch (const Error& e) {
    if (warning) *warning = e.what();
    return {};
  }
}

Profile find_profile(const std::string& name, const std::string& path) {
  const auto all = load_profiles(path);
  for (const auto& p : all)
    if (p.name == name) return p;
  std::string known;
  for (const auto& p : all) known += (known.empty() ? "" : ", ") + p.name;
  throw Error(
      "no profile " + quote_text(name, 64) + " in " + path +
      (known.empty() ? std::string(" (none saved yet: popup90 profile save NAME --T ..)") : " (saved: " + known + ")"));
}

Profile save_profile(const Profile& p, const std::string& path) {
  check_profile_name(p.name);
  if (p.values.empty())
    throw Error("profile " + p.name + ": give at least one value (--T, --T_f, --g, --g_f, --nozzle)");
  for (const auto& [k, v] : p.values) check_value("profile " + p.name, k, v);
  ensure_directory(folder_of(resolve_links(path)));
  const FolderLock lock(path);  // two saves at once both land
  auto all = load_profiles(path);
  auto it = std::find_if(all.begin(), all.end(), [&](const Profile& q) { return q.name == p.name; });
  if (it == all.end()) it = all.insert(all.end(), Profile{p.name, {}});
  for (const auto& [k, v] : p.values) it->values[k] = v;
  check_applied("profile " + p.name, it->values);
  const Profile stored = *it;
  store(all, path);
  return stored;
}

void delete_profile(const std::string& name, const std::string& path) {
  const FolderLock lock(path);
  auto all = load_profiles(path);
  const auto it = std::find_if(all.begin(), all.end(), [&](const Profile& q) { return q.name == name; });
  if (it == all.end()) find_profile(name, path);  // throws, naming the saved ones
  all.erase(it);
  store(all, path);
}

void apply_profile(const Profile& p, std::map<std::string, double>& overrides) {
  for (const auto& [k, v] : p.values) overrides.emplace(k, v);
}

namespace {
// Why `j` is not a parameter sets file popup90 wrote ("" when it is one): only OpenSCAD's keys and
// ours, and recognisably ours: our list of sets, or (OpenSCAD 2025 drops unknown keys when the
// Customizer saves a set) our "design" set.
std::string not_ours(const json& j) {
  if (!j.is_object()) return "it is not a JSON object";
  for (const auto& [k, v] : j.items())
    if (k != "fileFormatVersion" && k != "parameterSets" && k != "popup90-sets")
      return "it has the key " + quote_text(k) + ", which neither OpenSCAD nor popup90 writes there";
  if (!j.contains("parameterSets") || !j["parameterSets"].is_object()) return "it has no \"parameterSets\" object";
  for (const auto& [k, v] : j["parameterSets"].items())
    if (!v.is_object()) return "its parameter set " + quote_text(k) + " is not an object";
  if (j.contains("popup90-sets")) {
    if (!j["popup90-sets"].is_array()) return "its \"popup90-sets\" is not a list";
    for (const auto& n : j["popup90-sets"])
      if (!n.is_string()) return "its \"popup90-sets\" lists something other than names";
    return "";
  }
  return j["parameterSets"].contains("design") ? ""
                                               : "popup90 did not write it (no \"popup90-sets\", no \"design\" set)";
}

json parse_sets(const std::string& path, const std::string& text) {
  JsonLimits limits;
  limits.depth = 8;
  limits.string = 65536;
  return parse_json_strict(text, path, limits);
}
}  // namespace

void check_parameter_sets_file(const std::string& path, const std::string& text, bool force) {
  if (force) return;
  std::string why;
  try {
    why = not_ours(parse_sets(path, text));
  } catch (const Error& e) {
    why = e.what();
  }
  if (!why.empty())
    throw Error(path + ": exists and is not popup90's parameter sets file (" + why +
                "); not writing over it (use --force to replace it, or choose another output folder)");
}

std::string parameter_sets_text(const std::optional<std::string>& old, const std::string& path,
                                const std::vector<Profile>& sets, const std::vector<std::string>& keys, bool force) {
  json j = json::object();
  if (old) {
    check_parameter_sets_file(path, *old, force);
    try {
      j = parse_sets(path, *old);
    } catch (const Error&) {
      j = json::object();  // forced over a file that is not JSON
    }
    if (!not_ours(j).empty() && !(j.is_object() && j.contains("parameterSets") && j["parameterSets"].is_object()))
      j = json::object();  // forced: replaced, unless it is someone's parameter sets (then merged)
  }
  json& all = j["parameterSets"];
  if (!all.is_object()) all = json::object();
  std::vector<std::string> earlier{"design"};  // ours without a list: OpenSCAD 2025 dropped it
  if (j.contains("popup90-sets") && j["popup90-sets"].is_array()) {
    earlier.clear();
    for (const auto& n : j["popup90-sets"])
      if (n.is_string()) earlier.push_back(n.get<std::string>());
  }
  for (const auto& n : earlier) all.erase(n);
  json ours = json::array();
  for (const auto& p : sets) {
    json v = json::object();
    for (const auto& k : keys)
      if (auto it = p.values.find(k); it != p.values.end()) v[k] = fmt_exact(it->second);
    all[p.name] = v;
    ours.push_back(p.name);
  }
  j["popup90-sets"] = ours;
  j["fileFormatVersion"] = "1";
  return j.dump(4) + "\n";
}

}  // namespace popup90
