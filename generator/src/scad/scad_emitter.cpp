#include "popup90/scad/scad_emitter.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <kainjow/mustache.hpp>

#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"
#include "resources.hpp"

namespace popup90 {

namespace {

// At the start of a line: a design file name written into a comment cannot forge it.
constexpr const char* kHashTag = "\n// popup90-hash: ";
constexpr const char* kPlaceholder = "0000000000000000";

// The print parameters as the generated file's special variables, in csg::Param order.
constexpr const char* kParamNames[csg::kParams] = {"$T", "$T_f", "$g", "$g_f"};

// Canonical number text: the shortest that reads back as the same double (so OpenSCAD computes
// with exactly the numbers the native engine uses), no "-0".
std::string canonical(double v) {
  if (v == 0) return "0";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
}  // namespace

std::string scad_expr(const csg::Expr& e) {
  std::string out;
  bool first = true;
  if (e.c != 0 || std::all_of(e.k.begin(), e.k.end(), [](double v) { return v == 0; })) {
    out = canonical(e.c);
    first = false;
  }
  for (int i = 0; i < csg::kParams; ++i) {
    double v = e.k[i];
    if (v == 0) continue;
    const bool neg = v < 0;
    v = std::fabs(v);
    std::string term = kParamNames[i];
    if (v == 0.5)
      term += " / 2";
    else if (v != 1)
      term = canonical(v) + " * " + term;
    if (first)
      out = (neg ? "-" : "") + term;
    else
      out += (neg ? " - " : " + ") + term;
    first = false;
  }
  return out;
}

namespace {

std::string num(double v) { return scad_expr(csg::Expr(v)); }
std::string pair(const csg::Expr& a, const csg::Expr& b) { return "[" + scad_expr(a) + ", " + scad_expr(b) + "]"; }

std::string slab_call(const csg::Slab& s) {
  std::ostringstream o;
  o << "p90_slab(x=" << pair(s.x0, s.x1) << ", y=" << pair(s.y_concave, s.y_far)
    << ", hinge=" << pair(s.hinge_concave, s.hinge_far) << ", bevel=" << (s.bevel ? "true" : "false");
  if (s.lip[0] != 0 || s.lip[1] != 0) o << ", lip=" << pair(s.lip[0], s.lip[1]);
  o << ");";
  return o.str();
}

std::string vec3(const Vec3& v) { return "[" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + "]"; }

// Prints a node at `indent`; statements end with ';' or a block.
void print_node(std::ostringstream& o, const csg::Node& n, int indent) {
  using Op = csg::Node::Op;
  const std::string pad(indent, ' ');
  const std::string note = n.comment.empty() ? "" : "  // " + n.comment;
  auto block = [&](const char* head) {
    o << pad << head << " {" << note << "\n";
    for (const auto& k : n.kids) print_node(o, *k, indent + 2);
    o << pad << "}\n";
  };
  switch (n.op) {
    case Op::unite:
      block("union()");
      break;
    case Op::intersect:
      block("intersection()");
      break;
    case Op::subtract:
      block("difference()");
      break;
    case Op::slab:
      o << pad << slab_call(n.slab) << note << "\n";
      break;
    case Op::cut:
      o << pad << "p90_cut(x=" << pair(n.cut.x0, n.cut.x1) << ", y=" << pair(n.cut.y0, n.cut.y1)
        << (n.top != 1 ? ", top=" + num(n.top) : "") << ");" << note << "\n";
      break;
    case Op::box:
      o << pad << "p90_box(x=" << pair(n.box.x0, n.box.x1) << ", y=" << pair(n.box.y0, n.box.y1)
        << ", z=" << pair(n.box.z0, n.box.z1) << ");" << note << "\n";
      break;
    case Op::target:
      o << pad << "target();" << note << "\n";
      break;
    case Op::call:
      o << pad << n.name << "();" << note << "\n";
      break;
    case Op::to_folded:
    case Op::to_flat: {
      const std::string head = n.op == Op::to_folded
                                   ? "p90_pose(\"" + std::string(to_string(n.kind)) + "\", " + vec3(n.pivot) + ", 90)"
                                   : "p90_flatten(\"" + std::string(to_string(n.kind)) + "\", " + vec3(n.pivot) + ")";
      if (n.kids.size() == 1 && n.kids[0]->op != Op::unite && n.comment.empty()) {
        std::ostringstream inner;
        print_node(inner, *n.kids[0], indent + 2);
        o << pad << head << "\n" << inner.str();
      } else {
        block(head.c_str());
      }
      break;
    }
    case Op::outline_cut: {
      std::string fill;
      for (const auto& ring : n.fill) {
        fill += fill.empty() ? "[" : ", ";
        std::string pts;
        for (const auto& q : ring)
          pts += (pts.empty() ? "[" : ", ") + std::string("[") + num(q[0]) + ", " + num(q[1]) + "]";
        fill += pts + "]";
      }
      const std::string head = "p90_outline_cut(x=" + pair(n.cut.x0, n.cut.x1) + ", y=" + pair(n.cut.y0, n.cut.y1) +
                               (n.top != 1 ? ", top=" + num(n.top) : "") +
                               (fill.empty() ? "" : ", fill=" + fill + "]") + ")";
      block(head.c_str());
      break;
    }
  }
}

std::string body_text(const csg::Node& n) {
  std::ostringstream o;
  print_node(o, n, 2);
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
  // Inlined into a standalone file: without the library's own hash line.
  static const std::string lib = [] {
    std::string t = resources::kScadLibrary;
    const std::string tag = std::string(kHashTag) + kPlaceholder;
    if (const auto pos = t.find(tag); pos != std::string::npos) t.erase(pos, tag.size());
    return t;
  }();
  return lib;
}

const std::string& scad_library_file() {
  static const std::string lib = stamp_hash(resources::kScadLibrary);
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

namespace {
// popup90.scad as the releases before it carried a content hash wrote it (fnv1a of the whole
// file, from the history of scad_lib/popup90.scad): such a copy is ours and unedited.
bool is_earlier_library(const std::string& text) {
  static const char* const earlier[] = {"10353114dcabc985", "1cfaede9ae2b0646", "1e6955f32b7933f4", "c89f8ea1b5c34010"};
  const std::string h = hex(fnv1a(text));
  return std::find(std::begin(earlier), std::end(earlier), h) != std::end(earlier);
}
}  // namespace

void check_generated_file(const std::string& path, const std::string& text, bool force) {
  if (force || is_earlier_library(text)) return;
  if (!is_generated_by_popup90(text))
    throw Error(path +
                ": exists and was not written by popup90 (or by an older one, without a content hash); "
                "not overwriting it (use --force)");
  if (!is_unedited(text))
    throw Error(path +
                ": was edited since popup90 wrote it; not overwriting it (use --force, or keep your copy elsewhere)");
}

std::string comment_text(const std::string& s) {
  std::string o;
  for (unsigned char c : s) o += (c < 0x20 || c >= 0x7f) ? '?' : static_cast<char>(c);
  return o;
}

namespace {
// Text safe inside an OpenSCAD string literal: as comment_text, with \ and " escaped.
std::string scad_string_text(const std::string& s) {
  std::string o;
  for (char c : comment_text(s)) {
    if (c == '\\' || c == '"') o += '\\';
    o += c;
  }
  return o;
}
}  // namespace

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
  // Module names: the design name as an OpenSCAD identifier ("double-torus" -> "double_torus").
  std::string ident = prog.name;
  for (char& c : ident)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  if (ident.empty() || std::isdigit(static_cast<unsigned char>(ident[0]))) ident = "p_" + ident;
  d.set("ident", ident);
  d.set("version", std::string(POPUP90_VERSION));
  d.set("source", comment_text(opt.source));
  d.set("summary", opt.summary);
  d.set("hash", std::string(kPlaceholder));
  d.set("T", num(prog.defaults.T));
  d.set("T_f", num(prog.defaults.T_f));
  d.set("g", num(prog.defaults.g));
  d.set("g_f", num(prog.defaults.g_f));
  d.set("nozzle", num(prog.defaults.nozzle));
  d.set("min_length", num(opt.min_length));
  list ranges;
  const ParamRanges& pr = prog.ranges;
  for (const auto& [name, r] :
       {std::pair<const char*, const ParamRange&>{"T", pr.T}, {"T_f", pr.T_f}, {"g", pr.g}, {"g_f", pr.g_f}}) {
    d.set(std::string(name) + "_range", num(r.lo) + ":" + num(r.step) + ":" + num(r.hi));
    data e;
    e.set("name", std::string(name));
    e.set("lo", num(r.lo));
    e.set("hi", num(r.hi));
    e.set("lo_why", scad_string_text(r.lo_why));
    e.set("hi_why", scad_string_text(r.hi_why));
    ranges.push_back(e);
  }
  d.set("ranges", ranges);
  d.set("has_target", opt.has_target ? data::type::bool_true : data::type::bool_false);
  d.set("standalone", opt.standalone ? data::type::bool_true : data::type::bool_false);
  d.set("library", scad_library_text());
  list patches;
  int max_id = 0;
  for (const auto& p : prog.patches) {
    data e;
    max_id = std::max(max_id, p.ref.component);
    e.set("component", std::to_string(p.ref.component));
    e.set("kind", std::string(to_string(p.ref.kind)));
    e.set("pivot", "[" + num(p.pivot.x) + ", " + num(p.pivot.y) + ", " + num(p.pivot.z) + "]");
    e.set("module", p.module);
    e.set("doc", p.doc);
    e.set("body", body_text(*p.body));
    patches.push_back(e);
  }
  d.set("patches", patches);
  d.set("max_id", std::to_string(std::max(max_id, 1)));
  list modules;
  for (const auto& m : prog.modules) {
    data e;
    e.set("module", m.name);
    e.set("doc", m.doc);
    e.set("body", body_text(*m.body));
    modules.push_back(e);
  }
  d.set("modules", modules);
  d.set("target_file", prog.target_file);
  return stamp_hash(tmpl.render(d));
}

}  // namespace popup90
