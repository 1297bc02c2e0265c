#include "popup90/model/constraints.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "popup90/base/error.hpp"

namespace popup90 {

const char* to_string(Rule r) {
  switch (r) {
    case Rule::connectivity:
      return "connectivity";
    case Rule::no_overlap:
      return "no overlap";
    case Rule::maximum_size:
      return "maximum size";
    case Rule::minimum_height:
      return "minimum height";
    case Rule::minimum_width:
      return "minimum width";
    case Rule::fold_length:
      return "fold length";
    case Rule::sliver:
      return "sliver";
  }
  return "?";
}

std::vector<std::string> violation_lines(const std::string& file, const std::vector<Violation>& v, size_t max) {
  std::vector<std::string> out;
  for (size_t i = 0; i < v.size() && i < max; ++i) out.push_back(file + ": " + v[i].str());
  if (v.size() > max) {
    std::map<std::string, size_t> by_rule;
    for (size_t i = max; i < v.size(); ++i) by_rule[to_string(v[i].rule)]++;
    std::string rest;
    for (const auto& [rule, n] : by_rule) rest += (rest.empty() ? "" : ", ") + std::to_string(n) + " " + rule;
    out.push_back(file + ": ... and " + std::to_string(v.size() - max) + " more (" + rest + ")");
  }
  return out;
}

std::string Violation::str() const {
  return (component == 0 ? std::string("base") : "component " + std::to_string(component)) + ": " + to_string(rule) +
         ": " + message;
}

namespace {

constexpr double kTol = 1e-9;  // absorbs rounding of sums; every bound below is in mm

std::string range(double a, double b) { return "[" + fmt_len(a) + ", " + fmt_len(b) + "]"; }

// Children of `id` that straddle its fold `which` (all children for the base).
std::vector<int> fold_children(const Kinematics& k, int id, PatchKind which) {
  std::vector<int> r;
  for (int c : k.component(id).children) {
    const FoldKind a = k.component(c).attach;
    if (id == 0 || (which == PatchKind::vertical ? a == FoldKind::vertical : a == FoldKind::horizontal)) r.push_back(c);
  }
  return r;
}

// X range of the support a fold of `id` is hinged to.
std::pair<double, double> support_range(const Kinematics& k, int id, PatchKind which) {
  const ComponentGeometry& g = k.component(id);
  if (id == 0) return {g.x0, g.x1};
  const PatchRef s = which == PatchKind::vertical ? g.floor_support : g.wall_support;
  const ComponentGeometry& sg = k.component(s.component);
  return {std::max(g.x0, sg.x0), std::min(g.x1, sg.x1)};
}

}  // namespace

std::vector<HingePiece> hinge_pieces(const Kinematics& k, const PrintParams& p, int id, PatchKind which) {
  auto [lo, hi] = support_range(k, id, which);
  std::vector<HingePiece> pieces;
  if (hi - lo <= kTol) return pieces;
  pieces.push_back({lo, hi});
  for (int c : fold_children(k, id, which)) {
    const ComponentGeometry& cg = k.component(c);
    const double c0 = cg.x0 - p.g, c1 = cg.x1 + p.g;
    std::vector<HingePiece> next;
    for (const auto& s : pieces) {
      if (c1 <= s.x0 || c0 >= s.x1) {
        next.push_back(s);
        continue;
      }
      if (c0 > s.x0 + kTol) next.push_back({s.x0, c0});
      if (c1 < s.x1 - kTol) next.push_back({c1, s.x1});
    }
    pieces = std::move(next);
  }
  return pieces;
}

std::vector<HingeGap> hinge_gaps(const Kinematics& k, const PrintParams& p) {
  std::vector<HingeGap> out;
  const double h = p.g_f / 2, d = 0.05, u = std::max(h, p.T_f) + d;
  out.push_back({"the base fold", hinge_pieces(k, p, 0, PatchKind::vertical), 0, -h - d, h + d});
  for (const auto& c : k.components()) {
    if (c.id == 0) continue;
    const std::string id = "component " + std::to_string(c.id);
    const std::vector<HingePiece> whole{{c.x0, c.x1}};
    // Vertical patches run toward +y' from their concave fold, horizontal ones toward −y'.
    out.push_back({"the concave fold of the vertical patch of " + id, hinge_pieces(k, p, c.id, PatchKind::vertical),
                   c.Y_V + h, c.Y_V - d, c.Y_V + p.g_f + d});
    out.push_back({"the concave fold of the horizontal patch of " + id, hinge_pieces(k, p, c.id, PatchKind::horizontal),
                   c.Y_H - h, c.Y_H - p.g_f - d, c.Y_H + d});
    out.push_back({"the convex fold of " + id + " (vertical side)", whole, c.Y_C - h / 2, c.Y_C - u, c.Y_C + u});
    out.push_back({"the convex fold of " + id + " (horizontal side)", whole, c.Y_C + h / 2, c.Y_C - u, c.Y_C + u});
  }
  return out;
}

std::vector<Violation> check_constraints(const Design& d, const Kinematics& k) {
  std::vector<Violation> out;
  const PrintParams& p = d.print;
  auto add = [&](int id, Rule r, std::string msg) { out.push_back({id, r, std::move(msg)}); };
  const Rect card = k.card();

  // Maximum size: the flat card on the bed, every component on the card.
  const double card_w = card.width(), card_l = card.length();
  if (card_w > p.bed[0] + kTol || card_l > p.bed[1] + kTol)
    add(0, Rule::maximum_size,
        "flat card " + fmt_len(card_w) + " x " + fmt_len(card_l) + " mm does not fit the bed " + fmt_len(p.bed[0]) +
            " x " + fmt_len(p.bed[1]) + " mm" +
            (card_l <= p.bed[0] + kTol && card_w <= p.bed[1] + kTol ? " (it would fit rotated by 90 degrees)" : ""));
  if (p.T > p.bed[2] + kTol)
    add(0, Rule::maximum_size, "thickness T = " + fmt_len(p.T) + " exceeds the bed height " + fmt_len(p.bed[2]));

  for (const auto& g : k.components()) {
    if (g.id == 0) continue;
    const Rect f = k.footprint(g.id);
    if (f.x0 < card.x0 - kTol || f.x1 > card.x1 + kTol)
      add(g.id, Rule::maximum_size,
          "x range " + range(f.x0, f.x1) + " leaves the base card " + range(card.x0, card.x1));
    if (f.y0 < card.y0 - kTol || f.y1 > card.y1 + kTol)
      add(g.id, Rule::maximum_size,
          "flat footprint y " + range(f.y0, f.y1) + " leaves the base card " + range(card.y0, card.y1));

    // Minimum height: every patch and every free length it leaves on its parent fold >= T.
    const double w_front = g.attached.w - g.b, v_above = g.attached.v - g.a;
    if (g.a < p.T - kTol) add(g.id, Rule::minimum_height, "height " + fmt_len(g.a) + " < T = " + fmt_len(p.T));
    if (g.b < p.T - kTol) add(g.id, Rule::minimum_height, "depth " + fmt_len(g.b) + " < T = " + fmt_len(p.T));
    if (w_front < p.T - kTol)
      add(g.id, Rule::minimum_height,
          "depth " + fmt_len(g.b) + " leaves " + fmt_len(w_front) + " of the " + fmt_len(g.attached.w) +
              " mm floor in front, < T = " + fmt_len(p.T));
    if (v_above < p.T - kTol)
      add(g.id, Rule::minimum_height,
          "height " + fmt_len(g.a) + " leaves " + fmt_len(v_above) + " of the " + fmt_len(g.attached.v) +
              " mm wall above, < T = " + fmt_len(p.T));

    // Minimum width.
    if (g.x1 - g.x0 < p.nozzle - kTol)
      add(g.id, Rule::minimum_width, "width " + fmt_len(g.x1 - g.x0) + " < nozzle = " + fmt_len(p.nozzle));
  }

  // Connectivity and fold length, fold by fold: what remains of each concave fold after the
  // cut-outs of the children straddling it is the hinge that carries the patch.
  for (const auto& g : k.components()) {
    for (PatchKind which : {PatchKind::vertical, PatchKind::horizontal}) {
      if (g.id == 0 && which == PatchKind::horizontal) continue;  // the base has one fold
      const std::string fold_name = g.id == 0 ? "the base fold" : std::string("its ") + to_string(which) + " fold";
      auto [lo, hi] = support_range(k, g.id, which);
      if (g.id != 0 && hi - lo <= kTol) {
        const PatchRef s = which == PatchKind::vertical ? g.floor_support : g.wall_support;
        const ComponentGeometry& sg = k.component(s.component);
        add(g.id, Rule::connectivity,
            fold_name + " " + range(g.x0, g.x1) + " does not touch the patch it is hinged to (" + to_string(s.kind) +
                " patch of " + (s.component ? "component " + std::to_string(s.component) : std::string("the base")) +
                ", x " + range(sg.x0, sg.x1) + ")");
        continue;
      }
      const auto pieces = hinge_pieces(k, p, g.id, which);
      const auto kids = fold_children(k, g.id, which);
      std::string kid_list;
      for (int c : kids) kid_list += (kid_list.empty() ? "" : ", ") + std::to_string(c);
      if (pieces.empty()) {
        add(g.id, Rule::connectivity,
            fold_name + " " + range(lo, hi) + " is severed: the cut-outs of component" +
                (kids.size() > 1 ? "s " : " ") + kid_list + " (widened by g = " + fmt_len(p.g) + ") leave no hinge");
        continue;
      }
      for (const auto& s : pieces) {
        // An uncut fold as wide as the component is the minimum-width rule's business.
        if (kids.empty() && g.id != 0 && s.x0 <= g.x0 + kTol && s.x1 >= g.x1 - kTol) continue;
        if (s.x1 - s.x0 < p.nozzle - kTol)
          add(g.id, Rule::fold_length,
              fold_name + " keeps a hinge of " + fmt_len(s.x1 - s.x0) + " mm at x " + range(s.x0, s.x1) +
                  " < nozzle = " + fmt_len(p.nozzle) +
                  (kids.empty() ? ""
                                : " (next to component" + std::string(kids.size() > 1 ? "s " : " ") + kid_list + ")"));
      }
    }
  }

  // No overlap between unrelated footprints (gap >= g); no sliver between their cut-outs.
  const auto& cs = k.components();
  for (size_t i = 1; i < cs.size(); ++i) {
    for (size_t j = i + 1; j < cs.size(); ++j) {
      const ComponentGeometry &A = cs[i], &B = cs[j];
      if (k.related(A.id, B.id)) continue;
      const Rect a = k.footprint(A.id), b = k.footprint(B.id);
      const double gx = std::max(a.x0, b.x0) - std::min(a.x1, b.x1);  // > 0: apart in x
      const double gy = std::max(a.y0, b.y0) - std::min(a.y1, b.y1);
      const double gap = std::max(gx, gy);
      const int lo = std::min(A.id, B.id), hi = std::max(A.id, B.id);
      if (gap <= kTol) {
        add(lo, Rule::no_overlap,
            "flat footprint overlaps component " + std::to_string(hi) + " (x " + range(a.x0, a.x1) + " y " +
                range(a.y0, a.y1) + " vs x " + range(b.x0, b.x1) + " y " + range(b.y0, b.y1) + ")");
      } else if (gap < p.g - kTol) {
        add(lo, Rule::no_overlap,
            "flat footprint is " + fmt_len(gap) + " mm from component " + std::to_string(hi) +
                ", < g = " + fmt_len(p.g));
      } else if (gy < 0 && A.parent != B.parent) {
        // Side by side in x (siblings are covered by the fold-length rule): the strip between
        // their cut-outs is gx − 2g wide.
        const double strip = gx - 2 * p.g;
        if (strip > kTol && strip < p.nozzle - kTol) {
          const double mx = (std::min(a.x1, b.x1) + std::max(a.x0, b.x0)) / 2;
          const double my = (std::max(a.y0, b.y0) + std::min(a.y1, b.y1)) / 2;
          bool inside_other_hole = false;
          for (const auto& o : cs) {
            if (o.id == 0 || o.id == A.id || o.id == B.id) continue;
            const Rect f = k.footprint(o.id);
            if (mx > f.x0 - p.g && mx < f.x1 + p.g && my > f.y0 && my < f.y1) inside_other_hole = true;
          }
          if (!inside_other_hole)
            add(lo, Rule::sliver,
                "the material between its cut-out and that of component " + std::to_string(hi) + " is " +
                    fmt_len(strip) + " mm wide (" + fmt_len(gx) + " apart minus 2 g), < nozzle = " + fmt_len(p.nozzle));
        }
      }
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Violation& l, const Violation& r) { return l.component < r.component; });
  return out;
}

}  // namespace popup90
