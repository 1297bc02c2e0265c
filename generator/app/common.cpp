// What the command groups share: print parameters from -D and --profile, the profiles offered as
// parameter sets, and text made safe for the terminal.
#include <cstdio>

#include "commands.hpp"
#include "popup90/pipeline/pipeline.hpp"

namespace popup90::cli {

void apply_named_profile(const std::string& name, std::map<std::string, double>& overrides) {
  if (name.empty()) return;
  const Profile p = find_profile(name);
  apply_profile(p, overrides);
  std::fprintf(stderr, "popup90: profile %s: %s\n", p.name.c_str(), p.summary().c_str());
}

std::map<std::string, double> overrides_of(const std::vector<std::string>& defines, const std::string& profile) {
  std::map<std::string, double> o;
  for (const auto& d : defines) parse_define(d, o);
  apply_named_profile(profile, o);
  return o;
}

std::vector<Profile> parameter_set_profiles() {
  std::string warning;
  std::vector<Profile> all = profiles_for_parameter_sets(&warning);
  if (!warning.empty())
    std::fprintf(stderr, "popup90: warning: %s; the Customizer's parameter sets list only the design's values\n",
                 warning.c_str());
  return all;
}

std::string terminal_text(const std::string& s) {
  std::string m;
  for (unsigned char c : s) {
    if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      m += b;
    } else {
      m += static_cast<char>(c);
    }
  }
  return m;
}

void print_error(const std::string& message) {
  const std::string m = "popup90: " + terminal_text(message) + "\n";
  std::fwrite(m.data(), 1, m.size(), stderr);
}

}  // namespace popup90::cli
