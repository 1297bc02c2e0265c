// Design edits (paper §4's place / resize / move / delete) and the tree listing.
#include "popup90/model/design_edit.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

#include "popup90/base/error.hpp"

namespace popup90 {

namespace {

const auto len = fmt_short;

// New sizes are rounded down to 0.1 mm so the file stays readable (never to zero).
double tenth_below(double v) {
  const double r = std::floor(v * 10 + 1e-9) / 10;
  return quantize(r > 0 ? r : v);
}

Component& find_mut(Design& d, int id) {
  for (auto& c : d.components)
    if (c.id == id) return c;
  throw Error("component " + std::to_string(id) + " is not in " + d.source_path);
}

bool on_fold(const Component& c, FoldRef f) {
  return c.parent == f.component && (f.component == 0 || c.fold == f.kind);
}

// Spans in X (the frame's coordinate, as OpenSCAD shows it): offset by the fold's left end.
std::string spans_text(const std::vector<Span>& spans, double left) {
  if (spans.empty()) return "none";
  std::string s;
  for (const auto& sp : spans) s += (s.empty() ? "" : ", ") + len(left + sp.x0) + ".." + len(left + sp.x1);
  return s;
}

}  // namespace

std::string to_string(FoldRef f) {
  return f.component == 0 ? std::string("base") : std::to_string(f.component) + "." + popup90::to_string(f.kind);
}

FoldRef parse_fold_ref(const Design& d, const std::string& text) {
  if (text == "base") return {0, FoldKind::base};
  const auto dot = text.find('.');
  const std::string id = text.substr(0, dot), kind = dot == std::string::npos ? "" : text.substr(dot + 1);
  const bool digits = !id.empty() && id.size() <= 10 && id.find_first_not_of("0123456789") == std::string::npos;
  const long long n = digits ? std::stoll(id) : 0;
  if (!digits || n > kMaxComponentId || (kind != "vertical" && kind != "horizontal"))
    throw Error(quote_text(text) +
                ": expected a fold: base, ID.vertical (the foot of V(ID)) or ID.horizontal (the back of H(ID))");
  if (!d.find(static_cast<int>(n))) throw Error(quote_text(text) + ": component " + id + " is not in " + d.source_path);
  return {static_cast<int>(n), kind == "vertical" ? FoldKind::vertical : FoldKind::horizontal};
}

std::vector<Span> free_spans(const Design& d, const Kinematics& k, FoldRef f) {
  const Fold& F = k.fold_of(f.component, f.kind);
  std::vector<Span> taken;
  for (const auto& c : d.components)
    if (on_fold(c, f)) taken.push_back({c.x - d.print.g, c.x + c.width + d.print.g});
  std::sort(taken.begin(), taken.end(), [](const Span& a, const Span& b) { return a.x0 < b.x0; });
  std::vector<Span> free;
  double at = 0;
  for (const auto& t : taken) {
    if (t.x0 > at) free.push_back({at, std::min(t.x0, F.u)});
    at = std::max(at, t.x1);
  }
  if (at < F.u) free.push_back({at, F.u});
  free.erase(std::remove_if(free.begin(), free.end(), [](const Span& s) { return !(s.length() > 0); }), free.end());
  return free;
}

int add_component(Design& d, FoldRef f, const Placement& p) {
  const Kinematics k(d);
  const Fold& F = k.fold_of(f.component, f.kind);
  std::vector<Span> spans = free_spans(d, k, f);
  const double least = d.print.nozzle;
  spans.erase(std::remove_if(spans.begin(), spans.end(), [&](const Span& s) { return s.length() < least; }),
              spans.end());
  if (spans.empty())
    throw Error("fold " + to_string(f) + " has no free part of at least the nozzle width (" + len(least) + " mm)");
  Span span = *std::max_element(spans.begin(), spans.end(),
                                [](const Span& a, const Span& b) { return a.length() < b.length(); });
  const double at = p.at ? *p.at - F.origin.x : 0;  // on the fold
  if (p.at) {
    // The span under the centre; past the fold's ends (a component may reach beyond its parent)
    // the nearest one. On a neighbour (or within g of it) there is no room.
    const bool on_fold = at >= 0 && at <= F.u;
    auto it = std::find_if(spans.begin(), spans.end(), [&](const Span& s) { return s.x0 <= at && at <= s.x1; });
    if (it == spans.end() && on_fold)
      throw Error("--at " + len(*p.at) + ": fold " + to_string(f) + " is taken there by another component (free: x " +
                  spans_text(spans, F.origin.x) + ")");
    span = it != spans.end() ? *it : at < 0 ? spans.front() : spans.back();
  }
  Component c;
  c.parent = f.component;
  c.fold = f.kind;
  // Default width: 0.8 of the span, and no wider than fits around an explicit centre.
  double width = kDefaultWidthShare * span.length();
  if (p.at && at > span.x0 && at < span.x1) width = std::min(width, 2 * std::min(at - span.x0, span.x1 - at));
  c.width = p.width ? quantize(*p.width) : tenth_below(width);
  c.height = p.height ? quantize(*p.height) : tenth_below(kDefaultHeightShare * F.v);
  c.depth = p.depth ? quantize(*p.depth) : tenth_below(kDefaultHeightShare * F.w);
  const double centre = p.at ? at : (span.x0 + span.x1) / 2;
  double x = std::round((centre - c.width / 2) * 10) / 10;
  // A default placement stays inside the span (never touching a neighbour); an explicit centre is
  // kept, even where the component reaches past its parent's end (allowed: it overlaps the fold).
  if (!p.at && c.width <= span.length()) x = std::clamp(x, span.x0, span.x1 - c.width);
  c.x = quantize(x);
  // The next id after the largest; past the largest id a design may hold (1e9), the smallest free one.
  int top = 0;
  for (const auto& o : d.components) top = std::max(top, o.id);
  c.id = top + 1;
  if (top >= kMaxComponentId)
    for (c.id = 1; d.find(c.id); ++c.id) {}
  d.components.push_back(c);
  return c.id;
}

void resize_component(Design& d, int id, const Resize& r) {
  Component& c = find_mut(d, id);
  if (r.width) {
    const double w = quantize(*r.width), shift = quantize((w - c.width) / 2);
    c.x = quantize(c.x - shift);
    c.width = w;
    for (auto& ch : d.components)
      if (ch.parent == id) ch.x = quantize(ch.x + shift);  // children stay where they are
  }
  if (r.height) c.height = quantize(*r.height);
  if (r.depth) c.depth = quantize(*r.depth);
}

void move_component(Design& d, int id, double dx) {
  Component& c = find_mut(d, id);
  c.x = quantize(c.x + dx);
}

std::vector<int> delete_component(Design& d, int id) {
  find_mut(d, id);
  std::vector<int> gone{id};
  std::set<int> doomed{id};
  // Components are stored parents first, so one pass finds every descendant.
  for (const auto& c : d.components)
    if (doomed.count(c.parent) && doomed.insert(c.id).second) gone.push_back(c.id);
  std::erase_if(d.components, [&](const Component& c) { return doomed.count(c.id) > 0; });
  return gone;
}

std::string tree_text(const Design& d) {
  const Kinematics k(d);
  std::string s = d.name + ": base " + len(d.base.width) + " x " + len(d.base.height) + " x " + len(d.base.depth) +
                  " mm (width x height x depth), " + std::to_string(d.components.size()) + " component" +
                  (d.components.size() == 1 ? "" : "s") + (d.target ? ", target " + d.target->file : "") + "\n";
  auto fold_line = [&](const std::string& indent, FoldRef f) {
    const Fold& F = k.fold_of(f.component, f.kind);
    s += indent + to_string(f) + " fold at y " + len(F.origin.y) + ", z " + len(F.origin.z) + ", x " + len(F.origin.x) +
         ".." + len(F.origin.x + F.u) + " (wall " + len(F.v) + ", floor " + len(F.w) + "): free x " +
         spans_text(free_spans(d, k, f), F.origin.x) + "\n";
  };
  fold_line("", {0, FoldKind::base});
  std::function<void(int, const std::string&)> children = [&](int parent, const std::string& indent) {
    std::vector<const Component*> kids;
    for (const auto& c : d.components)
      if (c.parent == parent) kids.push_back(&c);
    std::sort(kids.begin(), kids.end(), [&](auto* a, auto* b) {
      return std::pair(a->fold, k.component(a->id).x0) < std::pair(b->fold, k.component(b->id).x0);
    });
    for (size_t i = 0; i < kids.size(); ++i) {
      const Component& c = *kids[i];
      const ComponentGeometry& g = k.component(c.id);
      const bool last = i + 1 == kids.size();
      s += indent + (last ? "└── " : "├── ") + std::to_string(c.id) + " on " + to_string(FoldRef{c.parent, c.fold}) +
           ": x " + len(g.x0) + ".." + len(g.x1) + " (offset " + len(c.x) + "), width " + len(c.width) + ", height " +
           len(c.height) + ", depth " + len(c.depth) + "\n";
      const std::string in = indent + (last ? "    " : "│   ");
      fold_line(in, {c.id, FoldKind::vertical});
      fold_line(in, {c.id, FoldKind::horizontal});
      children(c.id, in);
    }
  };
  children(0, "");
  return s;
}

void fit_base_to_target(Design& d, const Box3& box, double margin, double behind) {
  const Vec3 size = box.max - box.min;
  const double wall_y = box.max.y - behind * size.y, floor_z = box.min.z + kSink;
  auto whole = [](double v) { return quantize(std::ceil(v - 1e-9)); };  // whole millimetres
  d.base.width = whole(size.x + 2 * margin);
  d.base.height = whole(box.max.z - floor_z + margin);
  d.base.depth = whole(wall_y - box.min.y + margin);
  auto mm = [](double v) { return std::round(v * 1000) / 1000; };
  d.target->translate = {mm(d.base.width / 2 - (box.min.x + box.max.x) / 2), mm(-wall_y), mm(-floor_z)};
}

}  // namespace popup90
