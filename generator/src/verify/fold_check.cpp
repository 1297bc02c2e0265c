// CGAL translation unit #3 (inexact kernel, AABB trees): the fold check. Each body keeps one
// AABB tree in its own 90° frame; at every θ the other body's points and edges are moved into
// that frame by the relative pose, so no tree is rebuilt while the pop-up folds.
#include "popup90/verify/fold_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "popup90/base/parallel.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace popup90 {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Tri = K::Triangle_3;
using Tris = std::vector<Tri>;
using Primitive = CGAL::AABB_triangle_primitive<K, Tris::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

K::Point_3 pt(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3 vec(const K::Point_3& p) { return {p.x(), p.y(), p.z()}; }

struct Body {
  PatchRef ref;
  std::vector<Vec3> pts;                             // 90° frame
  std::vector<std::pair<uint32_t, uint32_t>> edges;  // each once
  Tris tris;
  std::unique_ptr<Tree> tree;
  Box3 box;
};

// A hinge between two bodies: its axis (a line along x) is carried by body `on`.
struct Hinge {
  size_t i, j;
  size_t on;
  Vec3 at90;  // a point of the axis at 90°, in body `on`'s frame
};

double axis_distance(const Vec3& w, const Vec3& a) { return std::hypot(w.y - a.y, w.z - a.z); }

}  // namespace

FoldCheck check_fold(const Kinematics& k, const PrintParams& p, const std::vector<PatchBody>& in,
                     const FoldCheckOptions& o) {
  const double zone = o.hinge_zone > 0 ? o.hinge_zone : 2 * p.T + p.g_f;
  std::vector<Body> bodies;
  for (const auto& pb : in) {
    Body b;
    b.ref = pb.ref;
    // Flat frame -> 90° frame: the inverse of the pose at 180°.
    const Pose to90 = k.pose(pb.ref, 180.0).inverse();
    for (const auto& v : pb.flat.vertices) b.pts.push_back(to90.apply(v));
    if (b.pts.empty()) continue;
    b.box = {b.pts[0], b.pts[0]};
    for (const auto& v : b.pts) b.box.min = glm::min(b.box.min, v), b.box.max = glm::max(b.box.max, v);
    for (const auto& t : pb.flat.triangles) {
      // A zero-area triangle (collinear after rounding to double) bounds nothing, and CGAL's
      // segment-triangle construction asserts on it.
      const Tri tri(pt(b.pts[t[0]]), pt(b.pts[t[1]]), pt(b.pts[t[2]]));
      if (!tri.is_degenerate()) b.tris.push_back(tri);
      for (int e = 0; e < 3; ++e) {
        const uint32_t u = t[e], w = t[(e + 1) % 3];
        if (u < w) b.edges.emplace_back(u, w);  // a closed mesh has every edge both ways
      }
    }
    b.tree = std::make_unique<Tree>(b.tris.begin(), b.tris.end());
    b.tree->build();  // now: the steps below query it from both cores
    b.tree->accelerate_distance_queries();
    bodies.push_back(std::move(b));
  }
  auto index_of = [&](PatchRef r) -> std::optional<size_t> {
    for (size_t i = 0; i < bodies.size(); ++i)
      if (bodies[i].ref == r) return i;
    return std::nullopt;
  };
  // Hinges: base fold, each component's convex fold and its two concave folds.
  std::vector<Hinge> hinges;
  auto add = [&](PatchRef a, PatchRef b, PatchRef on, Vec3 at) {
    const auto i = index_of(a), j = index_of(b), n = index_of(on);
    if (i && j && n) hinges.push_back({std::min(*i, *j), std::max(*i, *j), *n, at});
  };
  add({0, PatchKind::vertical}, {0, PatchKind::horizontal}, {0, PatchKind::horizontal}, {0, 0, 0});
  for (const auto& c : k.components()) {
    if (c.id == 0) continue;
    const PatchRef v{c.id, PatchKind::vertical}, h{c.id, PatchKind::horizontal};
    add(v, h, v, k.rect90(v)[3]);
    add(v, c.floor_support, v, k.pivot(v));
    add(h, c.wall_support, h, k.pivot(h));
  }

  FoldCheck out;
  std::vector<bool> interfering(bodies.size() * bodies.size(), false);
  // One pair at one θ: clearance (outside hinge zones) and whether the surfaces cross there.
  struct Meet {
    double clearance = std::numeric_limits<double>::infinity();
    bool crossing = false;
    Vec3 where{0, 0, 0};  // world frame
  };
  auto measure = [&](size_t i, size_t j, const std::vector<Pose>& pose) -> std::optional<Meet> {
    const Body &A = bodies[i], &B = bodies[j];
    std::vector<Vec3> axes;  // hinge axis points, world frame
    for (const auto& h : hinges)
      if (h.i == std::min(i, j) && h.j == std::max(i, j)) axes.push_back(pose[h.on].apply(h.at90));
    auto in_zone = [&](const Vec3& w) {
      for (const auto& a : axes)
        if (axis_distance(w, a) < zone) return true;
      return false;
    };
    // World boxes (rotated corners), grown by `near`: most pairs stop here.
    auto world_box = [&](const Body& b, const Pose& ps) {
      Box3 r{Vec3(1e300), Vec3(-1e300)};
      for (int c = 0; c < 8; ++c) {
        const Vec3 q((c & 1) ? b.box.max.x : b.box.min.x, (c & 2) ? b.box.max.y : b.box.min.y,
                     (c & 4) ? b.box.max.z : b.box.min.z);
        const Vec3 w = ps.apply(q);
        r.min = glm::min(r.min, w), r.max = glm::max(r.max, w);
      }
      return r;
    };
    const Box3 wa = world_box(A, pose[i]), wb = world_box(B, pose[j]);
    for (int d = 0; d < 3; ++d)
      if (wa.min[d] > wb.max[d] + o.near || wb.min[d] > wa.max[d] + o.near) return std::nullopt;
    Meet m;
    // Points and edges of `from` against the tree of `to`, in `to`'s frame.
    auto one_way = [&](const Body& from, size_t fi, const Body& to, size_t ti) {
      const Pose world = pose[fi], rel = pose[fi].then(pose[ti].inverse());
      const Pose to_world = pose[ti];
      std::vector<char> skip(from.pts.size());
      std::vector<K::Point_3> moved(from.pts.size());
      for (size_t v = 0; v < from.pts.size(); ++v) {
        skip[v] = !axes.empty() && in_zone(world.apply(from.pts[v]));
        moved[v] = pt(rel.apply(from.pts[v]));
      }
      // Only what comes within `near` of `to`'s box can be nearer than `near` or cross it: the
      // tree is not asked about the rest (most of a body, at most poses).
      const Box3 reach{to.box.min - Vec3(o.near), to.box.max + Vec3(o.near)};
      auto inside = [&](const K::Point_3& q) {
        return q.x() >= reach.min.x && q.x() <= reach.max.x && q.y() >= reach.min.y && q.y() <= reach.max.y &&
               q.z() >= reach.min.z && q.z() <= reach.max.z;
      };
      for (size_t v = 0; v < from.pts.size(); ++v) {
        if (skip[v] || m.crossing || !inside(moved[v])) continue;
        const double d = std::sqrt(to.tree->squared_distance(moved[v]));
        if (d < m.clearance) m.clearance = d, m.where = world.apply(from.pts[v]);
      }
      if (m.crossing) return;
      for (const auto& [u, w] : from.edges) {
        if (skip[u] || skip[w]) continue;
        const K::Point_3 &a = moved[u], &b = moved[w];
        if (std::max(a.x(), b.x()) < to.box.min.x || std::min(a.x(), b.x()) > to.box.max.x ||
            std::max(a.y(), b.y()) < to.box.min.y || std::min(a.y(), b.y()) > to.box.max.y ||
            std::max(a.z(), b.z()) < to.box.min.z || std::min(a.z(), b.z()) > to.box.max.z)
          continue;  // misses `to`'s box, so its faces
        const K::Segment_3 s(a, b);
        // An edge whose ends round to one point (CGAL's segment-triangle test asserts on it): its
        // end is measured as a vertex above.
        if (s.is_degenerate() || !to.tree->do_intersect(s)) continue;
        if (axes.empty()) {
          m.crossing = true;
          m.where = world.apply(0.5 * (from.pts[u] + from.pts[w]));
          return;
        }
        // Joined pair: a crossing inside the other hinge zone is the hinge itself.
        std::vector<Tree::Intersection_and_primitive_id<K::Segment_3>::Type> hits;
        to.tree->all_intersections(s, std::back_inserter(hits));
        for (const auto& hit : hits)
          if (const K::Point_3* q = boost::get<K::Point_3>(&hit.first)) {
            if (!in_zone(to_world.apply(vec(*q)))) {
              m.crossing = true;
              m.where = to_world.apply(vec(*q));
              return;
            }
          } else {
            m.crossing = true;  // a segment lying in a face: coplanar contact
            m.where = world.apply(0.5 * (from.pts[u] + from.pts[w]));
            return;
          }
      }
    };
    one_way(A, i, B, j);
    one_way(B, j, A, i);
    if (m.crossing) m.clearance = 0;
    if (std::isinf(m.clearance)) return std::nullopt;  // no point within `near`: not measured
    return m;
  };

  auto poses_at = [&](double theta) {
    std::vector<Pose> ps;
    for (const auto& b : bodies) ps.push_back(k.pose(b.ref, theta));
    return ps;
  };
  auto joined = [&](size_t i, size_t j) {
    return std::any_of(hinges.begin(), hinges.end(), [&](const Hinge& h) { return h.i == i && h.j == j; });
  };
  auto contact_of = [&](size_t i, size_t j, double theta, const Meet& m) {
    return FoldContact{
        patch_name(bodies[i].ref), patch_name(bodies[j].ref), joined(i, j), theta, m.clearance, m.crossing, m.where};
  };
  auto bad = [&](const Meet& m) { return m.crossing || m.clearance < o.contact; };

  const int steps = std::max(o.steps, 2);
  std::vector<double> thetas;
  for (int s = 0; s < steps; ++s) thetas.push_back(180.0 - 90.0 * s / (steps - 1));
  struct Best {
    size_t i = 0, j = 0;
    int step = -1;
  } best;
  // Every pair at every step, on both cores (the trees are built and only read; the inexact
  // kernel keeps no shared state); then taken in order, as one after the other would.
  const size_t nb = bodies.size();
  std::vector<std::vector<std::optional<Meet>>> met(steps, std::vector<std::optional<Meet>>(nb * nb));
  parallel_for(
      size_t(steps),
      [&](size_t s) {
        const auto ps = poses_at(thetas[s]);
        for (size_t i = 0; i < nb; ++i)
          for (size_t j = i + 1; j < nb; ++j) met[s][i * nb + j] = measure(i, j, ps);
      },
      [](size_t) {});
  for (int s = 0; s < steps; ++s) {
    out.poses++;
    for (size_t i = 0; i < bodies.size(); ++i)
      for (size_t j = i + 1; j < bodies.size(); ++j) {
        const auto& m = met[s][i * nb + j];
        if (!m) continue;
        if (!out.measured || m->clearance < out.closest.clearance) {
          out.closest = contact_of(i, j, thetas[s], *m);
          best = {i, j, s};
        }
        out.measured = true;
        if (bad(*m) && !interfering[i * bodies.size() + j]) {
          interfering[i * bodies.size() + j] = true;
          // Bisect from the last clean step to the onset of the interference.
          double lo = s > 0 ? thetas[s - 1] : thetas[s], hi = thetas[s];
          Meet at = *m;
          for (int it = 0; s > 0 && it < 12; ++it) {
            const double mid = 0.5 * (lo + hi);
            const auto mm = measure(i, j, poses_at(mid));
            out.poses++;
            if (mm && bad(*mm))
              hi = mid, at = *mm;
            else
              lo = mid;
          }
          out.interferences.push_back(contact_of(i, j, hi, at));
        }
      }
  }
  // Refine the closest approach between its neighbouring steps (golden section).
  if (out.measured && out.closest.clearance > 0 && best.step >= 0) {
    double a = thetas[std::max(best.step - 1, 0)], b = thetas[std::min(best.step + 1, steps - 1)];
    const double phi = (std::sqrt(5.0) - 1) / 2;
    auto f = [&](double t) {
      out.poses++;
      const auto m = measure(best.i, best.j, poses_at(t));
      return m ? m->clearance : std::numeric_limits<double>::infinity();
    };
    double c = b - phi * (b - a), d = a + phi * (b - a), fc = f(c), fd = f(d);
    for (int it = 0; it < 16; ++it) {
      if (fc < fd)
        b = d, d = c, fd = fc, c = b - phi * (b - a), fc = f(c);
      else
        a = c, c = d, fc = fd, d = a + phi * (b - a), fd = f(d);
    }
    const double t = fc < fd ? c : d, ft = std::min(fc, fd);
    if (ft < out.closest.clearance) out.closest.clearance = ft, out.closest.theta = t;
  }
  return out;
}

}  // namespace popup90
