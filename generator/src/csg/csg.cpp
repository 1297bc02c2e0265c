#include "popup90/csg/csg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "popup90/base/error.hpp"

namespace popup90::csg {

Expr Expr::operator+(const Expr& o) const {
  Expr r = *this;
  r.c += o.c;
  for (int i = 0; i < kParams; ++i) r.k[i] += o.k[i];
  return r;
}
Expr Expr::operator-(const Expr& o) const { return *this + o * -1.0; }
Expr Expr::operator*(double s) const {
  Expr r = *this;
  r.c *= s;
  for (auto& v : r.k) v *= s;
  return r;
}

double Expr::eval(const PrintParams& p) const {
  const double vals[kParams] = {p.T, p.T_f, p.g, p.g_f};
  double r = c;
  for (int i = 0; i < kParams; ++i) r += k[i] * vals[i];
  return r;
}

double slab_depth(const Slab& s, const PrintParams& p, double at) {
  // The profile's top edge is t = 0; the deepest point of its other edges over `at` is the depth.
  const auto pts = slab_profile(s, p);
  double depth = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto& a = pts[i];
    const auto& b = pts[(i + 1) % pts.size()];
    if (a[0] == b[0] || at < std::min(a[0], b[0]) || at > std::max(a[0], b[0])) continue;
    depth = std::max(depth, a[1] + (b[1] - a[1]) * (at - a[0]) / (b[0] - a[0]));
  }
  return depth;
}

std::optional<PlanarBody> planar_body(const NodeP& body) {
  if (body->op == Node::Op::slab) return PlanarBody{body->slab, {}};
  if (body->op != Node::Op::subtract || body->kids.empty() || body->kids[0]->op != Node::Op::slab) return {};
  PlanarBody out{body->kids[0]->slab, {}};
  for (size_t i = 1; i < body->kids.size(); ++i) {
    if (body->kids[i]->op != Node::Op::cut) return {};
    out.cuts.push_back(body->kids[i]->cut);
  }
  return out;
}

double analytic_thickness(const PlanarBody& pb, const PrintParams& p, double x, double y) {
  const Slab& b = pb.slab;
  if (x < b.x0 || x > b.x1) return 0;
  const double dir = b.y_far >= b.y_concave ? 1.0 : -1.0;
  const double L = std::fabs(b.y_far - b.y_concave), t = (y - b.y_concave) * dir;
  if (t < 0 || t > L) return 0;
  for (const Cut& c : pb.cuts)
    if (x > c.x0.eval(p) && x < c.x1.eval(p) && y > c.y0.eval(p) && y < c.y1.eval(p)) return 0;
  return slab_depth(b, p, t);
}

double analytic_volume(const Program& prog, const PrintParams& p) {
  double vol = 0;
  for (const PatchSolid& s : prog.patches) {
    const auto pb = planar_body(s.body);
    if (!pb) throw Error("analytic volume: " + s.module + " is not a slab minus rectangle cuts");
    const Slab& b = pb->slab;
    const double ylo = std::min(b.y_concave, b.y_far), yhi = std::max(b.y_concave, b.y_far);
    const double dir = b.y_far >= b.y_concave ? 1.0 : -1.0, L = yhi - ylo;
    std::vector<double> xs{b.x0, b.x1}, ys{ylo, yhi};
    for (double t : {b.hinge_concave.eval(p), L - b.hinge_far.eval(p), L - p.T, L - p.T_f})
      ys.push_back(b.y_concave + dir * t);
    for (const Cut& c : pb->cuts) {
      xs.push_back(c.x0.eval(p)), xs.push_back(c.x1.eval(p));
      ys.push_back(c.y0.eval(p)), ys.push_back(c.y1.eval(p));
    }
    auto prep = [](std::vector<double>& v, double lo, double hi) {
      for (auto& e : v) e = std::clamp(e, lo, hi);
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
    };
    prep(xs, b.x0, b.x1);
    prep(ys, ylo, yhi);
    // Within a cell the thickness is linear in y and constant in x: the midpoint rule is exact.
    for (size_t i = 0; i + 1 < xs.size(); ++i)
      for (size_t j = 0; j + 1 < ys.size(); ++j)
        vol += (xs[i + 1] - xs[i]) * (ys[j + 1] - ys[j]) *
               analytic_thickness(*pb, p, (xs[i] + xs[i + 1]) / 2, (ys[j] + ys[j + 1]) / 2);
  }
  return vol;
}

}  // namespace popup90::csg

namespace popup90::csg {

namespace {
NodeP make(Node n) { return std::make_shared<const Node>(std::move(n)); }
NodeP group(Node::Op op, std::vector<NodeP> kids, std::string comment) {
  Node n;
  n.op = op;
  n.kids = std::move(kids);
  n.comment = std::move(comment);
  return make(std::move(n));
}
}  // namespace

NodeP unite(std::vector<NodeP> kids, std::string c) { return group(Node::Op::unite, std::move(kids), std::move(c)); }
NodeP intersect(std::vector<NodeP> kids, std::string c) {
  return group(Node::Op::intersect, std::move(kids), std::move(c));
}
NodeP subtract(std::vector<NodeP> kids, std::string c) {
  return group(Node::Op::subtract, std::move(kids), std::move(c));
}

NodeP slab_node(const Slab& s) {
  Node n;
  n.op = Node::Op::slab;
  n.slab = s;
  return make(std::move(n));
}
NodeP cut_node(const Cut& c, double top) {
  Node n;
  n.op = Node::Op::cut;
  n.cut = c;
  n.top = top;
  n.comment = c.why;
  return make(std::move(n));
}
NodeP box_node(const Box& b, std::string comment) {
  Node n;
  n.op = Node::Op::box;
  n.box = b;
  n.comment = std::move(comment);
  return make(std::move(n));
}
NodeP target_node() {
  Node n;
  n.op = Node::Op::target;
  return make(std::move(n));
}
namespace {
NodeP pose_node(Node::Op op, PatchKind kind, const Vec3& pivot, NodeP child) {
  Node n;
  n.op = op;
  n.kind = kind;
  n.pivot = pivot;
  n.kids = {std::move(child)};
  return make(std::move(n));
}
}  // namespace

NodeP to_folded(PatchKind kind, const Vec3& pivot, NodeP child) {
  return pose_node(Node::Op::to_folded, kind, pivot, std::move(child));
}
NodeP to_flat(PatchKind kind, const Vec3& pivot, NodeP child) {
  return pose_node(Node::Op::to_flat, kind, pivot, std::move(child));
}
NodeP call(const std::string& module) {
  Node n;
  n.op = Node::Op::call;
  n.name = module;
  return make(std::move(n));
}
NodeP outline_cut(const Cut& band, std::vector<NodeP> solids, double top, std::string comment,
                  std::vector<std::vector<std::array<double, 2>>> fill) {
  Node n;
  n.op = Node::Op::outline_cut;
  n.cut = band;
  n.kids = std::move(solids);
  n.top = top;
  n.comment = std::move(comment);
  n.fill = std::move(fill);
  return make(std::move(n));
}

// The profile of a slab in its (s, t) frame: s along the patch from the concave end, t depth
// below the top face. Union of the web layer (whole length plus lips, T_f deep) and the body
// (between the hinge gaps, T deep, under a 45° bevel at the far end when bevelled).
std::vector<std::array<double, 2>> slab_profile(const Slab& s, const PrintParams& p) {
  const double L = std::fabs(s.y_far - s.y_concave), T = p.T, Tf = p.T_f;
  const double hc = s.hinge_concave.eval(p), hf = s.hinge_far.eval(p);
  std::vector<std::array<double, 2>> pts{{-s.lip[0], 0}, {L + s.lip[1], 0}, {L + s.lip[1], Tf}};
  const double s_end = L - hf;  // body from hc to s_end
  auto depth = [&](double q) { return s.bevel ? std::min(T, L - q) : T; };
  if (s_end <= hc || depth(hc) <= Tf) {  // no body below the web
    pts.push_back({-s.lip[0], Tf});
    return pts;
  }
  // Walking back from the far end along the body's underside.
  const double s1 = s.bevel ? std::min(s_end, L - Tf) : s_end;  // last s where the body is deeper than the web
  pts.push_back({s1, Tf});
  if (depth(s1) > Tf) pts.push_back({s1, depth(s1)});
  if (s.bevel && L - T > hc && L - T < s1) pts.push_back({L - T, T});
  pts.push_back({hc, depth(hc)});
  pts.push_back({hc, Tf});
  pts.push_back({-s.lip[0], Tf});
  return pts;
}

}  // namespace popup90::csg
