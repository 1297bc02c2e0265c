#include "popup90/scad_emitter.hpp"

#include <cstdio>
#include <sstream>

#include <kainjow/mustache.hpp>

#include "popup90/error.hpp"
#include "resources.hpp"

namespace popup90 {

namespace {

constexpr const char* kHashTag = "// popup90-hash: ";
constexpr const char* kPlaceholder = "0000000000000000";

std::string num(double v) { return csg::Expr(v).scad(); }
std::string pair(const csg::Expr& a, const csg::Expr& b) { return "[" + a.scad() + ", " + b.scad() + "]"; }

std::string slab_call(const csg::Slab& s) {
  std::ostringstream o;
  o << "p90_slab(x=" << pair(s.x0, s.x1) << ", y=" << pair(s.y_concave, s.y_far)
    << ", hinge=" << pair(s.hinge_concave, s.hinge_far) << ", bevel=" << (s.bevel ? "true" : "false");
  if (s.lip[0] != 0 || s.lip[1] != 0) o << ", lip=" << pair(s.lip[0], s.lip[1]);
  o << ");";
  return o.str();
}

std::string body_of(const csg::PatchSolid& p) {
  if (p.cuts.empty()) return slab_call(p.slab);
  std::ostringstream o;
  o << "difference() {\n  " << slab_call(p.slab) << "\n";
  for (const auto& c : p.cuts)
    o << "  p90_cut(x=" << pair(c.x0, c.x1) << ", y=" << pair(c.y0, c.y1) << ");  // " << c.why << "\n";
  o << "}";
  return o.str();
}

uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ull;
  return h;
}

std::string hex(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace

const std::string& scad_library_text() {
  static const std::string lib = resources::kScadLibrary;
  return lib;
}

std::string stamp_hash(const std::string& text) {
  const std::string tag = std::string(kHashTag) + kPlaceholder;
  const auto pos = text.find(tag);
  if (pos == std::string::npos) return text;
  std::string out = text;
  out.replace(pos + std::string(kHashTag).size(), 16, hex(fnv1a(text)));
  return out;
}

bool is_generated_by_popup90(const std::string& text) { return text.find(kHashTag) != std::string::npos; }

bool is_unedited(const std::string& text) {
  const auto pos = text.find(kHashTag);
  if (pos == std::string::npos) return false;
  const size_t at = pos + std::string(kHashTag).size();
  if (text.size() < at + 16) return false;
  std::string blank = text;
  const std::string recorded = text.substr(at, 16);
  blank.replace(at, 16, kPlaceholder);
  return hex(fnv1a(blank)) == recorded;
}

std::string emit_scad(const csg::Program& prog, const ScadOptions& opt) {
  using kainjow::mustache::data;
  using kainjow::mustache::list;
  kainjow::mustache::mustache tmpl{std::string(resources::kScadTemplate)};
  if (!tmpl.is_valid()) throw Error("internal: invalid .scad template: " + tmpl.error_message());
  data d;
  d.set("name", prog.name);
  d.set("version", std::string(POPUP90_VERSION));
  d.set("source", opt.source);
  d.set("summary", opt.summary);
  d.set("hash", std::string(kPlaceholder));
  d.set("T", num(prog.defaults.T));
  d.set("T_f", num(prog.defaults.T_f));
  d.set("g", num(prog.defaults.g));
  d.set("g_f", num(prog.defaults.g_f));
  d.set("nozzle", num(prog.defaults.nozzle));
  d.set("min_length", num(opt.min_length));
  d.set("has_target", opt.has_target ? data::type::bool_true : data::type::bool_false);
  d.set("standalone", opt.standalone ? data::type::bool_true : data::type::bool_false);
  d.set("library", scad_library_text());
  list patches;
  for (const auto& p : prog.patches) {
    data e;
    e.set("kind", std::string(to_string(p.ref.kind)));
    e.set("pivot", "[" + num(p.pivot.x) + ", " + num(p.pivot.y) + ", " + num(p.pivot.z) + "]");
    e.set("module", p.module);
    e.set("doc", p.doc);
    e.set("body", body_of(p));
    patches.push_back(e);
  }
  d.set("patches", patches);
  return stamp_hash(tmpl.render(d));
}

}  // namespace popup90
