// Strict reader/writer of *.popup.json (SPEC §2). Every error names the file and the JSON path.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"
#include "popup90/base/json_reader.hpp"
#include "popup90/model/design_json.hpp"

namespace popup90 {

using json = nlohmann::json;

namespace {

constexpr double kMaxLength = 100000.0;  // 100 m: anything larger is a typo, not a pop-up
constexpr size_t kMaxComponents = 1000;  // the checks are quadratic; 500 measured in bench/
constexpr size_t kMaxDesignBytes = 16u << 20;

// Walks one JSON value with its path; errors carry "file: path: message".
class Reader {
 public:
  Reader(const json& j, std::string path, const std::string& file) : j_(j), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const std::string& msg) const { throw Error(file_ + ": " + path_ + ": " + msg); }

  const json& value() const { return j_; }
  const std::string& path() const { return path_; }

  Reader at(const std::string& key) const { return Reader(j_.at(key), path_.empty() ? key : path_ + "." + key, file_); }
  Reader at(size_t i) const { return Reader(j_.at(i), path_ + "[" + std::to_string(i) + "]", file_); }

  void expect_object(const std::set<std::string>& allowed, const std::set<std::string>& required) const {
    if (!j_.is_object()) fail("expected an object, got " + describe_json(j_));
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (!allowed.count(it.key())) {
        std::string list;
        for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
        throw Error(file_ + ": " + (path_.empty() ? "" : path_ + ".") + json_path_key(it.key()) +
                    ": unknown key (expected one of: " + list + ")");
      }
    }
    for (const auto& k : required)
      if (!j_.contains(k)) {
        if (path_.empty()) throw Error(file_ + ": missing required key \"" + k + "\"");
        fail("missing required key \"" + k + "\"");
      }
  }
  bool has(const std::string& k) const { return j_.contains(k); }

  double number() const {
    if (!j_.is_number()) fail("expected a number, got " + describe_json(j_));
    const double v = j_.get<double>();
    if (!std::isfinite(v)) fail("number is not finite");
    return v;
  }
  double length(bool allow_zero_or_negative = false) const {
    const double v = number();
    if (!allow_zero_or_negative && v <= 0) fail("must be > 0, got " + describe_json(j_));
    if (std::fabs(v) > kMaxLength) fail("is " + describe_json(j_) + " mm, more than the limit of 100000 mm");
    return v;
  }
  long integer(long min) const {
    if (!j_.is_number_integer()) fail("expected an integer, got " + describe_json(j_));
    const auto v = j_.get<long long>();
    if (v < min || v > kMaxComponentId)
      fail("must be an integer >= " + std::to_string(min) + ", got " + describe_json(j_));
    return static_cast<long>(v);
  }
  bool boolean() const {
    if (!j_.is_boolean()) fail("expected true or false, got " + describe_json(j_));
    return j_.get<bool>();
  }
  std::string string() const {
    if (!j_.is_string()) fail("expected a string, got " + describe_json(j_));
    return j_.get<std::string>();
  }
  std::array<double, 3> vec3(bool positive) const {
    if (!j_.is_array() || j_.size() != 3) fail("expected an array of 3 numbers, got " + describe_json(j_));
    std::array<double, 3> r{};
    for (size_t i = 0; i < 3; ++i) r[i] = at(i).length(!positive);
    return r;
  }

 private:
  const json& j_;
  std::string path_;
  const std::string& file_;
};

FoldKind parse_fold(const Reader& r) {
  const std::string s = r.string();
  if (s == "base") return FoldKind::base;
  if (s == "vertical") return FoldKind::vertical;
  if (s == "horizontal") return FoldKind::horizontal;
  r.fail("must be \"base\", \"vertical\" or \"horizontal\", got " + quote_text(s));
}

std::string stem_of(const std::string& path) {
  std::string f = path.substr(path.find_last_of('/') + 1);
  for (const char* ext : {".popup.json", ".json"}) {
    const std::string e = ext;
    if (f.size() > e.size() && f.compare(f.size() - e.size(), e.size(), e) == 0)
      return f.substr(0, f.size() - e.size());
  }
  return f;
}

}  // namespace

Design parse_design(const std::string& text, const std::string& file) {
  JsonLimits limits;
  limits.arrays["components"] = {kMaxComponents, "components"};
  const json j = parse_json_strict(text, file, limits);
  const Reader root(j, "", file);
  if (!j.is_object()) throw Error(file + ": expected a JSON object at the top level");
  root.expect_object({"format", "name", "base", "target", "print", "components"}, {"format", "base", "components"});
  Design d;
  d.source_path = file;
  if (root.at("format").string() != "popup90/1")
    root.at("format").fail("unsupported format " + quote_text(root.at("format").string()) +
                           " (expected \"popup90/1\")");
  d.name = root.has("name") ? root.at("name").string() : stem_of(file);
  const Reader& named = root.has("name") ? root.at("name") : root;
  if (d.name.empty() ||
      d.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos)
    named.fail("name " + quote_text(d.name) + " must be letters, digits, '_' or '-' (it names the output files)");
  // NAME.fold_000.png, the longest output name, must fit the file systems' 255 bytes.
  if (d.name.size() > kMaxNameLength)
    named.fail("name of " + std::to_string(d.name.size()) + " characters, more than " + std::to_string(kMaxNameLength) +
               " (it names the output files)");

  const Reader b = root.at("base");
  b.expect_object({"width", "height", "depth"}, {"width", "height", "depth"});
  d.base = {quantize(b.at("width").length()), quantize(b.at("height").length()), quantize(b.at("depth").length())};

  if (root.has("target")) {
    const Reader t = root.at("target");
    t.expect_object({"file", "scale", "up", "rotate", "translate", "repair"}, {"file"});
    Target tg;
    tg.file = t.at("file").string();
    if (tg.file.empty()) t.at("file").fail("must not be empty");
    if (t.has("scale")) tg.scale = t.at("scale").length();
    if (t.has("up")) {
      const std::string up = t.at("up").string();
      if (!valid_up_axis(up)) {
        std::string list;
        for (const auto& a : kUpAxes) list += (list.empty() ? "\"" : ", \"") + a + "\"";
        t.at("up").fail("must be one of " + list + ", got " + quote_text(up));
      }
      tg.up = up;
    }
    if (t.has("translate")) tg.translate = t.at("translate").vec3(false);
    if (t.has("repair")) tg.repair = t.at("repair").boolean();
    if (t.has("rotate")) {
      tg.rotate = t.at("rotate").vec3(false);
      for (size_t i = 0; i < 3; ++i)
        if (std::abs(tg.rotate[i]) > 360) t.at("rotate").at(i).fail("must be within ±360 degrees");
    }
    d.target = tg;
  }

  if (root.has("print")) {
    const Reader p = root.at("print");
    p.expect_object({"T", "T_f", "g", "g_f", "nozzle", "bed"}, {});
    auto opt = [&](const char* k, double& v) {
      if (!p.has(k)) return;
      v = p.at(k).length();
      if (const std::string why = print_value_problem(k, v); !why.empty()) p.at(k).fail(why);
    };
    opt("T", d.print.T);
    opt("T_f", d.print.T_f);
    opt("g", d.print.g);
    opt("g_f", d.print.g_f);
    opt("nozzle", d.print.nozzle);
    if (p.has("bed")) d.print.bed = p.at("bed").vec3(true);
    if (d.print.T_f >= d.print.T)
      (p.has("T_f") ? p.at("T_f") : p)
          .fail("hinge thickness T_f = " + fmt_len(d.print.T_f) +
                " must be less than the patch thickness T = " + fmt_len(d.print.T));
  }

  const Reader cs = root.at("components");
  if (!cs.value().is_array()) cs.fail("expected an array of components, got " + describe_json(cs.value()));
  if (cs.value().size() > kMaxComponents)
    cs.fail(std::to_string(cs.value().size()) + " components, more than popup90's limit of " +
            std::to_string(kMaxComponents));
  std::map<int, size_t> where;
  for (size_t i = 0; i < cs.value().size(); ++i) {
    const Reader c = cs.at(i);
    c.expect_object({"id", "parent", "fold", "x", "width", "height", "depth"},
                    {"id", "parent", "fold", "x", "width", "height", "depth"});
    Component k;
    k.id = static_cast<int>(c.at("id").integer(1));
    k.parent = static_cast<int>(c.at("parent").integer(0));
    k.fold = parse_fold(c.at("fold"));
    k.x = quantize(c.at("x").length(true));
    k.width = quantize(c.at("width").length());
    k.height = quantize(c.at("height").length());
    k.depth = quantize(c.at("depth").length());
    if (auto [it, fresh] = where.emplace(k.id, i); !fresh)
      c.at("id").fail("duplicate id " + std::to_string(k.id) + " (also components[" + std::to_string(it->second) +
                      "])");
    if (k.parent == k.id) c.at("parent").fail("component " + std::to_string(k.id) + " is its own parent");
    if ((k.fold == FoldKind::base) != (k.parent == 0))
      c.at("fold").fail(k.parent == 0 ? "a child of the base (parent 0) must use fold \"base\""
                                      : "fold \"base\" is only for children of the base (parent 0), parent is " +
                                            std::to_string(k.parent));
    d.components.push_back(k);
  }
  // Parents must exist and the parent links must reach the base (no cycles).
  for (size_t i = 0; i < d.components.size(); ++i) {
    const Component& k = d.components[i];
    if (k.parent != 0 && !where.count(k.parent))
      cs.at(i).at("parent").fail("parent " + std::to_string(k.parent) + " is not a component of this design");
    int p = k.parent;
    for (size_t steps = 0; p != 0; ++steps) {
      if (steps > d.components.size())
        cs.at(i).at("parent").fail("parent links of component " + std::to_string(k.id) + " form a cycle");
      p = d.components[where[p]].parent;
    }
  }
  // Parents before children, otherwise file order (stable).
  std::vector<Component> sorted;
  std::set<int> placed{0};
  while (sorted.size() < d.components.size())
    for (const auto& k : d.components)
      if (!placed.count(k.id) && placed.count(k.parent)) sorted.push_back(k), placed.insert(k.id);
  d.components = std::move(sorted);
  return d;
}

Design load_design(const std::string& path) {
  // A 1000-component design is about 150 KB (300 KB pretty-printed): 16 MiB is not a design.
  return parse_design(read_text_file(path, kMaxDesignBytes), path);
}

namespace {
// The shortest decimal that reads back as the same design: design lengths (on the 1/4096 mm
// grid, `grid`) need only quantize back to themselves, so "30.4" stays "30.4"; other numbers
// read back exactly. Integers have no ".0". Writing what was read is the identity.
std::string num(double v, bool grid = false) {
  if (v == 0) v = 0;  // no "-0"
  for (int digits = 0; digits <= 17 && std::fabs(v) < 1e15; ++digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    const double back = std::strtod(buf, nullptr);
    if (grid ? quantize(back) == v : back == v) return buf;
  }
  return json(v).dump();
}
std::string len(double v) { return num(v, true); }
std::string vec(const std::array<double, 3>& v) { return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]"; }
}  // namespace

std::string design_to_json(const Design& d) {
  std::ostringstream o;
  o << "{\n  \"format\": \"popup90/1\",\n  \"name\": " << json(d.name).dump() << ",\n";
  o << "  \"base\": {\"width\": " << len(d.base.width) << ", \"height\": " << len(d.base.height)
    << ", \"depth\": " << len(d.base.depth) << "},\n";
  if (d.target) {
    const Target& t = *d.target;
    o << "  \"target\": {\"file\": " << json(t.file).dump() << ", \"scale\": " << num(t.scale) << ", \"up\": \"" << t.up
      << "\"";
    if (t.rotate != std::array<double, 3>{0, 0, 0}) o << ", \"rotate\": " << vec(t.rotate);
    o << ", \"translate\": " << vec(t.translate) << (t.repair ? "" : ", \"repair\": false") << "},\n";
  }
  const PrintParams& p = d.print;
  o << "  \"print\": {\"T\": " << num(p.T) << ", \"T_f\": " << num(p.T_f) << ", \"g\": " << num(p.g)
    << ", \"g_f\": " << num(p.g_f) << ", \"nozzle\": " << num(p.nozzle) << ", \"bed\": " << vec(p.bed) << "},\n";
  o << "  \"components\": [";
  for (size_t i = 0; i < d.components.size(); ++i) {
    const Component& c = d.components[i];
    o << (i ? ",\n" : "\n") << "    {\"id\": " << c.id << ", \"parent\": " << c.parent << ", \"fold\": \""
      << to_string(c.fold) << "\", \"x\": " << len(c.x) << ", \"width\": " << len(c.width)
      << ", \"height\": " << len(c.height) << ", \"depth\": " << len(c.depth) << "}";
  }
  o << (d.components.empty() ? "]\n}\n" : "\n  ]\n}\n");
  return o.str();
}

}  // namespace popup90
