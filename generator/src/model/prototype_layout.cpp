#include "popup90/model/prototype_layout.hpp"

#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"

namespace popup90 {

namespace {

double to_number(const std::string& s, const std::string& where) {
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size() || !std::isfinite(v)) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    throw Error(where + ": " + quote_text(s) + " is not a number");
  }
}

}  // namespace

Design import_prototype_layout(const std::string& path, const Base& base, double scale,
                               std::vector<std::string>* warnings) {
  std::istringstream in(read_text_file(path, 64u << 20));
  if (!(scale > 0) || !std::isfinite(scale)) throw Error("--scale must be a number > 0");
  Design d;
  d.base = {quantize(base.width), quantize(base.height), quantize(base.depth)};
  d.source_path = path;
  std::string name = path.substr(path.find_last_of('/') + 1);
  if (auto dot = name.find('.'); dot != std::string::npos) name = name.substr(0, dot);
  d.name = name;

  std::string line;
  int lineno = 0;
  std::set<int> ids;
  // The prototype's own loader drops the last line; we read every non-empty line, with or
  // without a final newline, and accept CRLF.
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::string where = path + ":" + std::to_string(lineno);
    std::map<std::string, std::string> f;
    std::stringstream fields(line);
    std::string field;
    while (std::getline(fields, field, '/')) {
      const auto sp = field.find_last_of(' ');
      if (sp == std::string::npos) throw Error(where + ": field " + quote_text(field) + " has no value");
      const std::string key = field.substr(0, sp), value = field.substr(sp + 1);
      if (!f.emplace(key, value).second) throw Error(where + ": field " + quote_text(key) + " appears twice");
    }
    for (const char* k : {"id", "parent_id", "depend", "v rel_org", "v u", "v v", "h rel_org", "h w"})
      if (!f.count(k)) throw Error(where + ": missing field \"" + std::string(k) + "\"");
    auto pair = [&](const std::string& k) {
      const std::string& s = f[k];
      const auto comma = s.find(',');
      if (comma == std::string::npos) throw Error(where + ": \"" + k + "\" must be two numbers \"a,b\"");
      return std::pair{to_number(s.substr(0, comma), where + ": " + k),
                       to_number(s.substr(comma + 1), where + ": " + k)};
    };
    auto integer = [&](const std::string& k) {
      const double v = to_number(f[k], where + ": " + k);
      if (v != std::floor(v) || v < 0 || v > 1e9) throw Error(where + ": \"" + k + "\" must be a non-negative integer");
      return static_cast<int>(v);
    };
    Component c;
    c.id = integer("id");
    c.parent = integer("parent_id");
    const int depend = integer("depend");
    if (depend > 2) throw Error(where + ": depend must be 0, 1 or 2, got " + f["depend"]);
    c.fold = depend == 2 ? FoldKind::base : depend == 0 ? FoldKind::vertical : FoldKind::horizontal;
    if (c.id == 0) throw Error(where + ": id 0 is the base and cannot be a component");
    if (!ids.insert(c.id).second) throw Error(where + ": duplicate id " + std::to_string(c.id));
    const auto [vx, vy] = pair("v rel_org");
    const auto [hx, hy] = pair("h rel_org");
    const double u = to_number(f["v u"], where + ": v u"), a = to_number(f["v v"], where + ": v v");
    const double b = to_number(f["h w"], where + ": h w");
    if (u <= 0 || a <= 0 || b <= 0) throw Error(where + ": v u, v v and h w must be > 0");
    auto check = [&](double l, double r, const char* what) {
      if (std::fabs(l - r) > 1e-6 && warnings)
        warnings->push_back(where + ": inconsistent layout: " + what + " (" + std::to_string(l) + " vs " +
                            std::to_string(r) + "); using the vertical-face value");
    };
    check(vx, hx, "v rel_org.x != h rel_org.x");
    check(vy, b, "v rel_org.y != h w");
    check(hy, a, "h rel_org.y != v v");
    if (f.count("h u")) check(u, to_number(f["h u"], where + ": h u"), "v u != h u");
    c.x = quantize(vx * scale);
    c.width = quantize(u * scale);
    c.height = quantize(a * scale);
    c.depth = quantize(b * scale);
    d.components.push_back(c);
  }
  if (d.components.empty()) throw Error(path + ": no components in the layout file");
  // Same tree rules as a design file: parents exist, fold base iff parent 0.
  for (const auto& c : d.components) {
    if (c.parent != 0 && !ids.count(c.parent))
      throw Error(path + ": component " + std::to_string(c.id) + ": parent " + std::to_string(c.parent) +
                  " does not exist");
    if ((c.fold == FoldKind::base) != (c.parent == 0))
      throw Error(path + ": component " + std::to_string(c.id) +
                  ": depend 2 (base fold) requires parent 0 and vice versa");
  }
  return d;
}

}  // namespace popup90
