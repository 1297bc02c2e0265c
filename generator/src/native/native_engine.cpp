// CGAL translation unit #2 (exact kernel): the native evaluation of the CSG tree. Booleans are
// corefinements of closed meshes with exact constructions, so coplanar faces and touching hinge
// webs are resolved exactly; coordinates are rounded to double only when a mesh leaves.
#include "popup90/native/native_engine.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <unordered_map>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/transform.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <polyclipping/clipper.hpp>

#include "popup90/base/error.hpp"
#include "popup90/csg/node_key.hpp"
#include "popup90/geom/clipper_rings.hpp"
#include "popup90/geom/projection.hpp"

namespace popup90 {

namespace {
using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using P3 = EK::Point_3;
using ESM = CGAL::Surface_mesh<P3>;
namespace PMP = CGAL::Polygon_mesh_processing;
using Poly2 = std::vector<std::array<double, 2>>;
constexpr double kClip = kClipperUnitsPerMm;
}  // namespace

struct Solid::Impl {
  ESM m;
};

Solid::Solid() : p_(std::make_shared<Impl>()) {}
Solid::Solid(std::shared_ptr<const Impl> p) : p_(std::move(p)) {}
bool Solid::empty() const { return p_->m.number_of_faces() == 0; }
size_t Solid::triangles() const { return p_->m.number_of_faces(); }

namespace {

Solid wrap(ESM&& m) {
  auto p = std::make_shared<Solid::Impl>();
  p->m = std::move(m);
  return Solid(p);
}

// Extrudes a simple polygon: pts are (u, v) pairs mapped by `to3(u, v, w)`, w in [w0, w1].
template <class F>
ESM prism(Poly2 pts, double w0, double w1, F to3) {
  // Consecutive duplicates (e.g. a web without lip ending where the body ends) would be degenerate.
  Poly2 clean;
  for (const auto& q : pts)
    if (clean.empty() || q != clean.back()) clean.push_back(q);
  while (clean.size() > 1 && clean.front() == clean.back()) clean.pop_back();
  pts = std::move(clean);
  ESM m;
  const size_t n = pts.size();
  std::vector<ESM::Vertex_index> lo(n), hi(n);
  for (size_t i = 0; i < n; ++i) {
    lo[i] = m.add_vertex(to3(pts[i][0], pts[i][1], w0));
    hi[i] = m.add_vertex(to3(pts[i][0], pts[i][1], w1));
  }
  std::vector<ESM::Vertex_index> cap_lo(lo.rbegin(), lo.rend());
  m.add_face(cap_lo);
  m.add_face(hi);
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    m.add_face(lo[i], lo[j], hi[j], hi[i]);
  }
  PMP::triangulate_faces(m);
  if (PMP::volume(m) < 0) PMP::reverse_face_orientations(m);
  return m;
}

ESM box_mesh(double x0, double x1, double y0, double y1, double z0, double z1) {
  const Poly2 rect{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return prism(rect, z0, z1, [](double u, double v, double w) { return P3(u, v, w); });
}

using clip::to_path;
Poly2 from_path(const ClipperLib::Path& p) { return clip::to_ring(p); }

// In double: an exact sum would force the exact value of every constructed point.
double volume_of(const ESM& m) {
  double v = 0;
  for (auto f : m.faces()) {
    std::array<Vec3, 3> q;
    int k = 0;
    for (auto u : CGAL::vertices_around_face(m.halfedge(f), m)) {
      const P3& p = m.point(u);
      q[k++] = Vec3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    }
    v += glm::dot(q[0], glm::cross(q[1], q[2])) / 6.0;
  }
  return v;
}

Box3 bbox_of(const ESM& m) {
  if (m.number_of_faces() == 0) return {};
  const CGAL::Bbox_3 b = PMP::bbox(m);
  return {{b.xmin(), b.ymin(), b.zmin()}, {b.xmax(), b.ymax(), b.zmax()}};
}

}  // namespace

namespace {
// A coordinate as a double, the same whatever was evaluated before: a lazy number's own double
// is the middle of its interval, which narrows once its exact value is computed. A point
// interval is the exact value already (corners, input vertices); others are rounded from it.
double rounded(const EK::FT& v) {
  const auto& a = v.approx();
  return a.inf() == a.sup() ? a.inf() : CGAL::to_double(v.exact());
}
}  // namespace

Mesh Solid::mesh() const {
  Mesh out;
  std::unordered_map<uint32_t, uint32_t> idx;
  const ESM& m = p_->m;
  for (auto v : m.vertices()) {
    const P3& p = m.point(v);
    idx[v.idx()] = static_cast<uint32_t>(out.vertices.size());
    out.vertices.push_back({rounded(p.x()), rounded(p.y()), rounded(p.z())});
  }
  for (auto f : m.faces()) {
    std::array<uint32_t, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(m.halfedge(f), m)) t[k++] = idx[v.idx()];
    out.triangles.push_back(t);
  }
  return out;
}

Box3 Solid::bbox() const { return bbox_of(p_->m); }
double Solid::volume() const { return volume_of(p_->m); }

std::vector<Solid> Solid::components() const {
  const ESM& m = p_->m;
  ESM& mm = const_cast<ESM&>(m);  // a temporary property map, removed again below
  auto fcc = mm.add_property_map<ESM::Face_index, std::size_t>("f:cc", 0).first;
  const size_t n = PMP::connected_components(mm, fcc);
  std::vector<ESM> parts(n);
  std::vector<std::unordered_map<uint32_t, ESM::Vertex_index>> maps(n);
  for (auto f : m.faces()) {
    const size_t c = fcc[f];
    std::vector<ESM::Vertex_index> vs;
    for (auto v : CGAL::vertices_around_face(m.halfedge(f), m)) {
      auto [it, fresh] = maps[c].emplace(v.idx(), ESM::Vertex_index());
      if (fresh) it->second = parts[c].add_vertex(m.point(v));
      vs.push_back(it->second);
    }
    parts[c].add_face(vs);
  }
  mm.remove_property_map(fcc);
  std::vector<Solid> out;
  for (auto& p : parts) out.push_back(wrap(std::move(p)));
  return out;
}

namespace {
enum class Bool { unite, intersect, subtract };

ESM boolean(const ESM& a, const ESM& b, Bool op) {
  if (op == Bool::unite) {
    if (a.number_of_faces() == 0) return b;
    if (b.number_of_faces() == 0) return a;
  } else if (op == Bool::intersect) {
    if (a.number_of_faces() == 0 || b.number_of_faces() == 0) return ESM();
  } else if (a.number_of_faces() == 0 || b.number_of_faces() == 0) {
    return a;
  }
  // Disjoint bounding boxes decide without corefinement.
  const CGAL::Bbox_3 ba = PMP::bbox(a), bb = PMP::bbox(b);
  if (!CGAL::do_overlap(ba, bb)) {
    if (op == Bool::intersect) return ESM();
    if (op == Bool::subtract) return a;
    ESM both = a;  // apart: the union is both meshes side by side
    both.join(b);
    return both;
  }
  ESM A = a, B = b, out;
  bool ok = false;
  switch (op) {
    case Bool::unite:
      ok = PMP::corefine_and_compute_union(A, B, out);
      break;
    case Bool::intersect:
      ok = PMP::corefine_and_compute_intersection(A, B, out);
      break;
    case Bool::subtract:
      ok = PMP::corefine_and_compute_difference(A, B, out);
      break;
  }
  if (!ok) throw Error("native engine: a boolean produced a non-manifold result");
  return out;
}

// A − (B1 ∪ … ∪ Bn): many cuts are united first (balanced; apart ones are only joined) and
// subtracted in one corefinement. One at a time, every cut re-triangulates the faces it crosses
// together with all earlier cuts' edges: quadratic, and the exact numbers it leaves in the kept
// points piled up to 15 GB on 500 components (now 0.14 GB). Cuts that touch face to face can make
// the union non-manifold: then one at a time after all.
// A few cuts, or cuts that all overlap each other (the blocks of a sweep), go faster one at a
// time: their union would be corefinements of its own. `cuts` holds no empty mesh.
bool unite_cuts_first(const std::vector<const ESM*>& cuts) {
  if (cuts.size() < 8) return false;
  size_t overlaps = 0;
  std::vector<CGAL::Bbox_3> boxes;
  for (const ESM* m : cuts) boxes.push_back(PMP::bbox(*m));
  for (size_t i = 0; i < boxes.size() && overlaps <= 2 * cuts.size(); ++i)
    for (size_t j = i + 1; j < boxes.size(); ++j) overlaps += CGAL::do_overlap(boxes[i], boxes[j]);
  return overlaps <= 2 * cuts.size();  // sparse: each meets a couple of others
}

// A − (B1 ∪ … ∪ Bn) with the cuts united first (balanced; apart ones are only joined); throws
// when their union is not manifold.
ESM subtract_united(const ESM& a, const std::vector<const ESM*>& cuts) {
  std::vector<ESM> level;
  for (const ESM* m : cuts) level.push_back(*m);
  while (level.size() > 1) {
    std::vector<ESM> next;
    for (size_t i = 0; i + 1 < level.size(); i += 2) next.push_back(boolean(level[i], level[i + 1], Bool::unite));
    if (level.size() % 2) next.push_back(std::move(level.back()));
    level = std::move(next);
  }
  return boolean(a, level[0], Bool::subtract);
}

ESM subtract_all(const ESM& a, std::vector<const ESM*> cuts) {
  std::erase_if(cuts, [](const ESM* m) { return m->number_of_faces() == 0; });
  if (cuts.empty()) return a;
  if (unite_cuts_first(cuts)) try {
      return subtract_united(a, cuts);
    } catch (const Error&) {}
  ESM r = a;
  for (const ESM* m : cuts) r = boolean(r, *m, Bool::subtract);
  return r;
}

}  // namespace

struct NativeEngine::State {
  PrintParams params;
  Mesh target_mesh;  // as given (serves() compares it)
  ESM target;
  bool has_target = false;
  // Solids by node content, with the forget_unused() round that last used them.
  struct Entry {
    csg::Key key;
    Solid solid;
    std::shared_ptr<const std::vector<Solid>> pieces;  // its connected pieces, once asked
    uint64_t used = 0;
  };
  std::unordered_map<csg::Key, Entry, csg::KeyHash> cache;
  uint64_t round = 1;
  std::map<std::pair<double, double>, ESM> crops;  // x range -> target within it

  // One question about one program: its node keys, and its modules by name.
  struct Request {
    explicit Request(const csg::Program& p) : prog(p) {}
    const csg::Program& prog;
    csg::NodeKeys keys{prog};                                                  // finds the modules calls name
    std::unordered_map<const csg::Node*, std::pair<csg::NodeP, Entry*>> memo;  // holds the node
  };
  size_t computed = 0;
  Entry& store(const csg::Key& key, Solid s) {
    computed++;
    Entry& e = cache[key];
    e.key = key, e.solid = std::move(s), e.used = round;
    return e;
  }
  Entry* find(const csg::Key& key) {
    const auto it = cache.find(key);
    if (it == cache.end()) return nullptr;
    it->second.used = round;
    return &it->second;
  }
  Entry& subtract(Request& rq, const csg::Node& n);
  ESM compute(Request& rq, const csg::Node& n);  // a node's solid from its children's
  Entry& entry(Request& rq, const csg::NodeP& n);
  Solid eval(Request& rq, const csg::NodeP& n) { return entry(rq, n).solid; }
  const std::vector<Solid>& pieces(Request& rq, const csg::NodeP& n);
  ClipperLib::Paths outline_projection(Request& rq, const csg::Node& n);
  ClipperLib::Paths outline_rings(Request& rq, const csg::Node& n);
  ESM component_body(Request& rq, const csg::PatchSolid& a, const csg::PatchSolid& b);

  // The target cut to an x range around `b` (all of it when the range is most of it). Every
  // region a patch meets the target in lies within its component's x range, so X ∩ target =
  // X ∩ crop exactly, and one crop serves all of a component's patches and sweeps. Crops are cut
  // from the smallest crop that holds them (see plan_crops), not from the whole target.
  using Range = std::pair<double, double>;
  static Range range_of(double xmin, double xmax) {
    // Margins off the 1/4096 mm design grid, so crop planes meet no design face.
    return {std::floor(xmin) - 1 - 1.0 / 1024, std::ceil(xmax) + 1 + 1.0 / 1024};
  }
  bool worth_cropping(const Range& r, const Range& within) const {
    return r.second - r.first < 0.6 * (within.second - within.first);
  }
  Range target_range() const {
    const CGAL::Bbox_3 t = PMP::bbox(target);
    return {t.xmin(), t.xmax()};
  }
  const ESM& crop(const Range& r) {
    if (auto it = crops.find(r); it != crops.end()) return it->second;
    const ESM* src = &target;
    double best = 1e300;
    for (const auto& [k, m] : crops)
      if (k.first <= r.first && k.second >= r.second && k.second - k.first < best) src = &m, best = k.second - k.first;
    if (src->number_of_faces() == 0) return crops[r] = ESM();  // no target there
    const CGAL::Bbox_3 t = PMP::bbox(*src);
    ESM m = boolean(*src, box_mesh(r.first, r.second, t.ymin() - 1, t.ymax() + 1, t.zmin() - 1, t.zmax() + 1),
                    Bool::intersect);
    return crops[r] = std::move(m);
  }
  const ESM& target_around(const CGAL::Bbox_3& b) {
    const Range r = range_of(b.xmin(), b.xmax());
    return worth_cropping(r, target_range()) ? crop(r) : target;
  }
  // Nested crops for the x ranges to come: halves, quarters, ... of them, each cut from its parent.
  void plan_crops(std::vector<Range> rs, const Range& parent) {
    if (rs.size() < 2) return;
    Range all{1e300, -1e300};
    for (const auto& r : rs) all = {std::min(all.first, r.first), std::max(all.second, r.second)};
    Range here = parent;
    if (worth_cropping(all, parent)) crop(all), here = all;
    std::sort(rs.begin(), rs.end());
    const auto mid = rs.begin() + rs.size() / 2;
    plan_crops({rs.begin(), mid}, here);
    plan_crops({mid, rs.end()}, here);
  }
};

NativeEngine::NativeEngine(const PrintParams& params, const Mesh* target) : st_(new State) {
  st_->params = params;
  if (target) {
    st_->has_target = true;
    st_->target_mesh = *target;
    std::vector<ESM::Vertex_index> vs;
    for (const auto& v : target->vertices) vs.push_back(st_->target.add_vertex(P3(v.x, v.y, v.z)));
    for (const auto& t : target->triangles) st_->target.add_face(vs[t[0]], vs[t[1]], vs[t[2]]);
  }
}
NativeEngine::~NativeEngine() = default;

namespace {
bool same_values(const PrintParams& p, const PrintParams& q) {
  return p.T == q.T && p.T_f == q.T_f && p.g == q.g && p.g_f == q.g_f;
}
}  // namespace

bool NativeEngine::serves(const PrintParams& p, const Mesh* target) const {
  if (!same_values(p, st_->params)) return false;
  if (!target) return !st_->has_target;
  return st_->has_target && target->vertices == st_->target_mesh.vertices &&
         target->triangles == st_->target_mesh.triangles;
}

size_t NativeEngine::computed() const { return st_->computed; }

NativeEngine& NativeEngine::at(const PrintParams& p) {
  if (same_values(p, st_->params)) return *this;
  for (const auto& e : others_)
    if (same_values(p, e->st_->params)) return *e;
  others_.push_back(std::make_unique<NativeEngine>(p, st_->has_target ? &st_->target_mesh : nullptr));
  // Planned alike, but the target's crops do not depend on the parameters: the same meshes, not
  // cut again (they were a quarter of generate on bunny00, the ranges' corners cutting them 4 times more).
  others_.back()->planned_ = planned_;
  others_.back()->st_->crops = st_->crops;
  return *others_.back();
}

size_t NativeEngine::forget_unused() {
  others_.clear();  // asked for by one build only
  std::erase_if(st_->cache, [&](const auto& kv) { return kv.second.used < st_->round; });
  st_->round++;
  return st_->cache.size();
}

namespace {
// Exact pose: flat <-> 90°, Kinematics::pose(ref, 180) and its inverse (the reference; a unit
// test holds them equal). All arithmetic on exact numbers, so to_flat(to_folded(p)) == p and the
// same 90° point reached through two patches lands on the same flat point.
EK::Aff_transformation_3 pose_transform(PatchKind kind, const Vec3& o, bool to_folded) {
  using FT = EK::FT;
  const FT ox(o.x), oy(o.y), oz(o.z);
  const EK::Vector_3 pivot(ox, oy, oz), flat(ox, oy + oz, FT(0));  // M_180(o)
  if (kind == PatchKind::horizontal)
    return EK::Aff_transformation_3(CGAL::TRANSLATION, to_folded ? pivot - flat : flat - pivot);
  // to_folded: p90 = o + R (p - flat), R: (y, z) -> (-z, y); to_flat: p = flat + R^-1 (p90 - o).
  const int s = to_folded ? 1 : -1;
  const EK::Aff_transformation_3 R(1, 0, 0, 0, 0, -s, 0, s, 0);
  const EK::Aff_transformation_3 from(CGAL::TRANSLATION, to_folded ? -flat : -pivot);
  const EK::Aff_transformation_3 to(CGAL::TRANSLATION, to_folded ? pivot : flat);
  return to * R * from;
}
}  // namespace

// The 2D outline of an outline cut: projection of its solids, offset by g (mitre, as OpenSCAD's
// offset(delta) in scad_lib's p90_outline_cut, the reference), with its fill polygons, within the band.
ClipperLib::Paths NativeEngine::State::outline_projection(Request& rq, const csg::Node& n) {
  ClipperLib::Clipper proj;
  for (const auto& k : n.kids)
    for (const Ring& ring : project_up(eval(rq, k).mesh())) proj.AddPath(to_path(ring), ClipperLib::ptSubject, true);
  ClipperLib::Paths outline;
  proj.Execute(ClipperLib::ctUnion, outline, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  return outline;
}

ClipperLib::Paths NativeEngine::State::outline_rings(Request& rq, const csg::Node& n) {
  const PrintParams& p = params;
  ClipperLib::Paths grown = clip::offset(outline_projection(rq, n), p.g), kept;
  for (const auto& f : n.fill) grown.push_back(to_path(f));
  ClipperLib::Clipper band;
  band.AddPaths(grown, ClipperLib::ptSubject, true);
  band.AddPath(to_path({{n.cut.x0.eval(p), n.cut.y0.eval(p)},
                        {n.cut.x1.eval(p), n.cut.y0.eval(p)},
                        {n.cut.x1.eval(p), n.cut.y1.eval(p)},
                        {n.cut.x0.eval(p), n.cut.y1.eval(p)}}),
               ClipperLib::ptClip, true);
  band.Execute(ClipperLib::ctIntersection, kept, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  ClipperLib::CleanPolygons(kept, 10);
  return kept;
}

// A node's solid is cached under the key of what it is made of: its own fields and its
// children's keys, where a call is the body it names and a subtraction counts only the cuts that
// reach its first child (see subtract). Its children are looked up first (cheap when cached), so
// an edit elsewhere in the tree finds every unchanged part again.
NativeEngine::State::Entry& NativeEngine::State::entry(Request& rq, const csg::NodeP& np) {
  using Op = csg::Node::Op;
  const csg::Node& n = *np;
  if (auto it = rq.memo.find(&n); it != rq.memo.end()) return *it->second.second;
  Entry* found = nullptr;
  if (n.op == Op::call) {
    found = &entry(rq, rq.keys.body(n.name));
  } else if (n.op == Op::subtract && n.kids.size() >= 2) {
    found = &subtract(rq, n);
  } else {
    std::vector<csg::Key> kids;
    for (const auto& k : n.kids) kids.push_back(k->op == Op::target ? csg::node_key(*k, {}) : entry(rq, k).key);
    const csg::Key key = csg::node_key(n, kids);
    found = find(key);
    if (!found) found = &store(key, wrap(compute(rq, n)));
  }
  rq.memo[&n] = {np, found};
  return *found;
}

// first − cuts. Empty cuts and cuts whose box misses the first child's change nothing when the
// cuts are subtracted one at a time, so they are not part of the key; and every step of that is
// kept (a − c1, a − c1 − c2, ...), so an edit to the last cut starts from the step before it. Many
// sparse cuts are united first (subtract_united) and keyed by all of them.
NativeEngine::State::Entry& NativeEngine::State::subtract(Request& rq, const csg::Node& n) {
  const Entry& a = entry(rq, n.kids[0]);
  std::vector<const Entry*> cuts;
  for (size_t i = 1; i < n.kids.size(); ++i)
    if (const Entry& c = entry(rq, n.kids[i]); !c.solid.empty()) cuts.push_back(&c);
  std::vector<const ESM*> meshes;
  for (const Entry* c : cuts) meshes.push_back(&c->solid.impl().m);
  if (unite_cuts_first(meshes)) {
    csg::Key key = csg::combine(a.key, {}, 1);
    for (const Entry* c : cuts) key = csg::combine(key, c->key, 2);
    if (Entry* e = find(key)) return *e;
    try {
      return store(key, wrap(subtract_united(a.solid.impl().m, meshes)));
    } catch (const Error&) {}  // their union is not manifold: one at a time after all
  }
  // One at a time: the longest step already made, then the rest.
  std::vector<csg::Key> steps{a.key};
  std::vector<const Entry*> reach;
  const bool none = a.solid.empty();
  const CGAL::Bbox_3 box = none ? CGAL::Bbox_3() : PMP::bbox(a.solid.impl().m);
  for (const Entry* c : cuts)
    if (!none && CGAL::do_overlap(box, PMP::bbox(c->solid.impl().m)))
      reach.push_back(c), steps.push_back(csg::combine(steps.back(), c->key, 3));
  size_t from = 0;  // cuts done in the longest step found (steps[0] is `a`, cached)
  Entry* done = nullptr;
  for (size_t j = steps.size(); j-- > 0 && !done;)
    if ((done = find(steps[j]))) from = j;
  if (!done) done = &store(steps[0], a.solid);
  Solid r = done->solid;
  for (size_t i = from; i < reach.size(); ++i) {
    r = wrap(boolean(r.impl().m, reach[i]->solid.impl().m, Bool::subtract));
    done = &store(steps[i + 1], r);
  }
  return *done;
}

ESM NativeEngine::State::compute(Request& rq, const csg::Node& n) {
  using Op = csg::Node::Op;
  const PrintParams& p = params;
  ESM r;
  switch (n.op) {
    case Op::call:
      break;  // entry()
    case Op::intersect:
      if (has_target &&
          std::any_of(n.kids.begin(), n.kids.end(), [](const csg::NodeP& k) { return k->op == Op::target; })) {
        bool first = true;
        for (const auto& k : n.kids) {
          if (k->op == Op::target) continue;
          const ESM& m = eval(rq, k).impl().m;
          r = first ? m : boolean(r, m, Bool::intersect);
          first = false;
        }
        if (r.number_of_faces() > 0) r = boolean(r, target_around(PMP::bbox(r)), Bool::intersect);
        break;
      }
      [[fallthrough]];
    case Op::subtract:  // one child (more: subtract())
    case Op::unite: {
      const Bool op = n.op == Op::unite ? Bool::unite : n.op == Op::intersect ? Bool::intersect : Bool::subtract;
      bool first = true;
      for (const auto& k : n.kids) {
        const ESM& m = eval(rq, k).impl().m;
        r = first ? m : boolean(r, m, op);
        first = false;
      }
      break;
    }
    case Op::slab: {
      const csg::Slab& s = n.slab;
      const double dir = s.y_far >= s.y_concave ? 1.0 : -1.0;
      r = prism(csg::slab_profile(s, p), s.x0, s.x1,
                [&](double u, double v, double w) { return P3(w, s.y_concave + dir * u, -v); });
      break;
    }
    case Op::cut:
      r = box_mesh(n.cut.x0.eval(p), n.cut.x1.eval(p), n.cut.y0.eval(p), n.cut.y1.eval(p), -p.T - 1, n.top);
      break;
    case Op::box:
      r = box_mesh(n.box.x0.eval(p), n.box.x1.eval(p), n.box.y0.eval(p), n.box.y1.eval(p), n.box.z0.eval(p),
                   n.box.z1.eval(p));
      break;
    case Op::target:
      if (!has_target) throw Error("native engine: the design has no target");
      r = target;
      break;
    case Op::to_folded:
    case Op::to_flat:
      r = eval(rq, n.kids.at(0)).impl().m;
      PMP::transform(pose_transform(n.kind, n.pivot, n.op == Op::to_folded), r);
      break;
    case Op::outline_cut: {
      // As OpenSCAD extrudes the 2D shape: a hole the fill polygons leave stays a hole (where the
      // builder's fill misses one at these values, this engine shows the floating material too).
      auto extrude = [&](const ClipperLib::Path& ring) {
        return prism(from_path(ring), -p.T - 1, n.top, [](double u, double v, double w) { return P3(u, v, w); });
      };
      ClipperLib::Clipper c;
      c.AddPaths(outline_rings(rq, n), ClipperLib::ptSubject, true);
      ClipperLib::PolyTree tree;
      c.Execute(ClipperLib::ctUnion, tree, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
      std::vector<const ClipperLib::PolyNode*> outers(tree.Childs.begin(), tree.Childs.end());
      while (!outers.empty()) {
        const ClipperLib::PolyNode* o = outers.back();
        outers.pop_back();
        if (o->Contour.size() < 3) continue;
        ESM part = extrude(o->Contour);
        for (const ClipperLib::PolyNode* h : o->Childs) {
          if (h->Contour.size() >= 3) part = boolean(part, extrude(h->Contour), Bool::subtract);
          outers.insert(outers.end(), h->Childs.begin(), h->Childs.end());  // islands in the hole
        }
        r = boolean(r, part, Bool::unite);
      }
      break;
    }
  }
  return r;
}

const std::vector<Solid>& NativeEngine::State::pieces(Request& rq, const csg::NodeP& n) {
  Entry& e = entry(rq, n);
  if (!e.pieces) e.pieces = std::make_shared<const std::vector<Solid>>(e.solid.components());
  return *e.pieces;
}

Solid NativeEngine::eval(const csg::Program& prog, const csg::NodeP& n) {
  State::Request rq{prog};
  return st_->eval(rq, n);
}

void NativeEngine::plan_target(const std::vector<csg::Interval>& x_ranges) {
  planned_ = x_ranges;
  if (!st_->has_target) return;
  std::vector<State::Range> rs;
  for (const auto& [x0, x1] : x_ranges) rs.push_back(State::range_of(x0, x1));
  st_->plan_crops(rs, st_->target_range());
}

std::vector<Box3> NativeEngine::pieces(const csg::Program& prog, const csg::NodeP& n) {
  State::Request rq{prog};
  std::vector<Box3> out;
  for (const Solid& s : st_->pieces(rq, n)) out.push_back(s.bbox());
  return out;
}

double NativeEngine::volume(const csg::Program& prog, const csg::NodeP& n) { return eval(prog, n).volume(); }

std::vector<csg::Interval> NativeEngine::x_cover(const csg::Program& prog, const csg::NodeP& n, const Box3& box) {
  State::Request rq{prog};
  // As a node of its own, so its pieces are cached like any other's.
  const csg::NodeP in =
      csg::intersect({n, csg::box_node({box.min.x, box.max.x, box.min.y, box.max.y, box.min.z, box.max.z})});
  std::vector<csg::Interval> iv;
  for (const Solid& c : st_->pieces(rq, in)) iv.emplace_back(c.bbox().min.x, c.bbox().max.x);
  std::sort(iv.begin(), iv.end());
  std::vector<csg::Interval> out;
  for (auto& i : iv) {
    if (!out.empty() && i.first <= out.back().second + 1e-9)
      out.back().second = std::max(out.back().second, i.second);
    else
      out.push_back(i);
  }
  return out;
}

bool NativeEngine::pieces_meet(const csg::Program& prog, const csg::NodeP& n, const std::vector<size_t>& which,
                               const Box3& box) {
  State::Request rq{prog};
  const auto& all = st_->pieces(rq, n);
  ESM kept;
  for (size_t i : which) kept = boolean(kept, all.at(i).impl().m, Bool::unite);
  const ESM b = box_mesh(box.min.x, box.max.x, box.min.y, box.max.y, box.min.z, box.max.z);
  return boolean(kept, b, Bool::intersect).number_of_faces() > 0;
}

std::vector<Ring> NativeEngine::shadow(const csg::Program& prog, const csg::NodeP& n) {
  return project_up(eval(prog, n).mesh());
}

std::vector<Ring> NativeEngine::outline_holes(const csg::Program& prog, const csg::NodeP& n, double grow) {
  State::Request rq{prog};
  std::vector<Poly2> out;
  for (auto p : st_->outline_rings(rq, *n)) {
    if (ClipperLib::Orientation(p)) continue;
    ClipperLib::ReversePath(p);
    for (const auto& g : clip::offset({p}, grow)) out.push_back(from_path(g));
  }
  return out;
}

std::vector<Ring> NativeEngine::outline_inlets(const csg::Program& prog, const csg::NodeP& n, double width,
                                               double grow) {
  State::Request rq{prog};
  using namespace ClipperLib;
  // Mitred (as the offset by g): a closing so leaves the outline's corners as they are and fills
  // what lies between its parts, and the tips of wedges sharper than 60 degrees between them.
  auto offset = [](const Paths& in, double d, JoinType join) { return clip::offset(in, d, join, 2.0, 0.01); };
  const Paths outline = st_->outline_projection(rq, *n);
  Clipper c;
  c.AddPaths(offset(offset(outline, width / 2, jtMiter), -width / 2, jtMiter), ptSubject, true);
  c.AddPaths(outline, ptClip, true);
  Paths added;
  c.Execute(ctDifference, added, pftNonZero, pftNonZero);
  // Without the skin the offsets' rounding leaves along the outline, and specks.
  added = offset(offset(added, -kSliceHair, jtMiter), kSliceHair, jtMiter);
  added.erase(std::remove_if(added.begin(), added.end(),
                             [](const Path& q) { return std::abs(Area(q)) < 1e-3 * kClip * kClip; }),
              added.end());
  std::vector<Ring> out;
  for (Path& q : offset(added, grow, jtRound)) {
    CleanPolygon(q, 10);
    if (q.size() >= 3 && Orientation(q)) out.push_back(from_path(q));
  }
  return out;
}

namespace {
// A patch body as (positive part) − cuts.
void split_body(const csg::NodeP& n, csg::NodeP& pos, std::vector<csg::NodeP>& cuts) {
  if (n->op == csg::Node::Op::subtract && n->kids.size() > 1) {
    split_body(n->kids[0], pos, cuts);
    cuts.insert(cuts.end(), n->kids.begin() + 1, n->kids.end());
  } else {
    pos = n;
  }
}
}  // namespace

// Both patches of a component, united: (A − Ca) ∪ (B − Cb) = (A ∪ B) − Ca − Cb when no cut of one
// meets the other's positive part (most cuts are shared: the cut-outs of their descendants).
// Uniting the plain parts first keeps the hinge overlap free of the cut-outs' coincident walls,
// whose corefinement dominated the print.
ESM NativeEngine::State::component_body(Request& rq, const csg::PatchSolid& a, const csg::PatchSolid& b) {
  csg::NodeP pa, pb;
  std::vector<csg::NodeP> ca, cb;
  split_body(a.body, pa, ca);
  split_body(b.body, pb, cb);
  const Solid A = eval(rq, pa), B = eval(rq, pb);
  auto has = [](const std::vector<csg::NodeP>& v, const csg::NodeP& c) {
    return std::find(v.begin(), v.end(), c) != v.end();
  };
  auto apart = [&](const std::vector<csg::NodeP>& cuts, const std::vector<csg::NodeP>& others, const Solid& other) {
    if (other.empty()) return true;
    const CGAL::Bbox_3 bo = PMP::bbox(other.impl().m);
    for (const auto& c : cuts) {
      if (has(others, c)) continue;
      const Solid m = eval(rq, c);
      if (!m.empty() && CGAL::do_overlap(PMP::bbox(m.impl().m), bo)) return false;
    }
    return true;
  };
  if (!apart(ca, cb, B) || !apart(cb, ca, A))
    return boolean(eval(rq, a.body).impl().m, eval(rq, b.body).impl().m, Bool::unite);
  std::vector<Solid> keep;
  for (const auto& c : ca) keep.push_back(eval(rq, c));
  for (const auto& c : cb)
    if (!has(ca, c)) keep.push_back(eval(rq, c));
  std::vector<const ESM*> cuts;
  for (const auto& k : keep) cuts.push_back(&k.impl().m);
  return subtract_all(boolean(A.impl().m, B.impl().m, Bool::unite), cuts);
}

namespace {

// Where the float rounding of an STL merged vertices of the exact print (a target grazing a slab
// plane leaves clusters of sub-micrometre edges there), the stored mesh pinches: edges of 4 or
// more faces, vertices whose faces form two fans. Those places are re-triangulated from the
// stored vertices themselves: the faces within `radius` of a defect are removed and each hole
// filled without new vertices (PMP::triangulate_hole), so storing changes nothing again. The
// radius grows from 5 um to 0.1 mm until the result is a closed manifold; `moved` gets how far
// the new faces lie from the removed ones (sampled), `replaced` how many faces were removed.
std::optional<Mesh> retriangulate_defects(const Mesh& stored, double* moved, size_t* replaced) {
  using IK = CGAL::Exact_predicates_inexact_constructions_kernel;
  using ISM = CGAL::Surface_mesh<IK::Point_3>;
  const auto& V = stored.vertices;
  const auto& F = stored.triangles;
  std::map<std::pair<uint32_t, uint32_t>, int> uses;
  for (const auto& t : F)
    for (int e = 0; e < 3; ++e) uses[std::minmax(t[e], t[(e + 1) % 3])]++;
  std::vector<char> bad(V.size(), 0);
  for (const auto& [e, n] : uses)
    if (n != 2) bad[e.first] = bad[e.second] = 1;
  {  // a vertex whose faces are not one fan
    std::vector<std::vector<uint32_t>> around(V.size());
    for (uint32_t f = 0; f < F.size(); ++f)
      for (uint32_t v : F[f]) around[v].push_back(f);
    for (uint32_t v = 0; v < V.size(); ++v) {
      const auto& fs = around[v];
      std::vector<uint32_t> fan(fs.size());
      std::iota(fan.begin(), fan.end(), 0u);
      std::function<uint32_t(uint32_t)> root = [&](uint32_t i) { return fan[i] == i ? i : fan[i] = root(fan[i]); };
      for (size_t i = 0; i < fs.size(); ++i)
        for (size_t j = i + 1; j < fs.size(); ++j) {
          int shared = 0;
          for (uint32_t a : F[fs[i]])
            for (uint32_t b : F[fs[j]]) shared += a == b;
          if (shared >= 2) fan[root(i)] = root(j);
        }
      size_t fans = 0;
      for (size_t i = 0; i < fs.size(); ++i) fans += root(i) == i;
      if (fans > 1) bad[v] = 1;
    }
  }
  std::vector<Vec3> defects;
  for (uint32_t v = 0; v < V.size(); ++v)
    if (bad[v]) defects.push_back(V[v]);
  if (defects.empty()) return std::nullopt;
  for (double radius = 0.005; radius <= 0.1 + 1e-12; radius *= 2) {
    std::vector<char> cut(F.size(), 0);
    std::vector<IK::Triangle_3> removed;
    auto point = [&](uint32_t v) { return IK::Point_3(V[v].x, V[v].y, V[v].z); };
    for (uint32_t f = 0; f < F.size(); ++f)
      for (uint32_t v : F[f])
        for (const Vec3& d : defects)
          if (!cut[f] && glm::length(V[v] - d) <= radius) {
            cut[f] = 1;
            removed.emplace_back(point(F[f][0]), point(F[f][1]), point(F[f][2]));
          }
    ISM sm;
    for (const Vec3& v : V) sm.add_vertex(IK::Point_3(v.x, v.y, v.z));
    bool ok = true;
    for (uint32_t f = 0; f < F.size() && ok; ++f)
      if (!cut[f])
        ok = sm.add_face(ISM::Vertex_index(F[f][0]), ISM::Vertex_index(F[f][1]), ISM::Vertex_index(F[f][2])) !=
             ISM::null_face();
    if (!ok) continue;  // the defects reach further than the faces removed
    std::vector<ISM::Halfedge_index> holes;
    PMP::extract_boundary_cycles(sm, std::back_inserter(holes));
    std::vector<ISM::Face_index> added;
    for (auto h : holes) PMP::triangulate_hole(sm, h, std::back_inserter(added));
    if (!CGAL::is_closed(sm)) continue;
    Mesh out;
    out.vertices = V;
    for (auto f : sm.faces()) {
      std::array<uint32_t, 3> t{};
      int k = 0;
      for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) t[k++] = static_cast<uint32_t>(v.idx());
      out.triangles.push_back(t);
    }
    out = as_stored(out);
    if (!analyze(out).closed_manifold()) continue;
    double far = 0;
    for (auto f : added) {
      std::array<IK::Point_3, 3> q;
      int k = 0;
      for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) q[k++] = sm.point(v);
      for (const IK::Point_3& x : {CGAL::centroid(q[0], q[1], q[2]), CGAL::midpoint(q[0], q[1]),
                                   CGAL::midpoint(q[1], q[2]), CGAL::midpoint(q[2], q[0])}) {
        double d2 = 1e300;
        for (const auto& t : removed) d2 = std::min(d2, CGAL::to_double(CGAL::squared_distance(x, t)));
        far = std::max(far, std::sqrt(d2));
      }
    }
    *moved = far, *replaced = removed.size();
    return out;
  }
  return std::nullopt;
}

}  // namespace

Mesh NativeEngine::print(const csg::Program& prog, const std::function<void(size_t, size_t)>& progress) {
  print_note_.clear();
  State::Request rq{prog};
  const auto& patches = prog.patches;
  const size_t n = patches.size();
  std::vector<ESM> parts;
  for (size_t i = 0; i < n; ++i) {
    if (progress) progress(i, n);
    if (i + 1 < n && patches[i + 1].ref.component == patches[i].ref.component) {
      parts.push_back(st_->component_body(rq, patches[i], patches[i + 1]));
      ++i;  // both patches are in that body
      if (progress) progress(i, n);
    } else {
      parts.push_back(st_->eval(rq, patches[i].body).impl().m);
    }
  }
  if (progress) progress(n, n);
  // Balanced union: neighbours in the patch order are mostly neighbours on the card, and no
  // corefinement runs against the whole accumulated print more than log2(n) times.
  while (parts.size() > 1) {
    std::vector<ESM> next;
    for (size_t i = 0; i + 1 < parts.size(); i += 2) next.push_back(boolean(parts[i], parts[i + 1], Bool::unite));
    if (parts.size() % 2) next.push_back(std::move(parts.back()));
    parts = std::move(next);
  }
  ESM all = parts.empty() ? ESM() : std::move(parts[0]);
  PMP::transform(EK::Aff_transformation_3(CGAL::TRANSLATION, EK::Vector_3(0, 0, st_->params.T)), all);
  Mesh out = wrap(ESM(all)).mesh();
  if (analyze(as_stored(out)).closed_manifold()) return out;
  // Exact results can hold features far below the float precision of an STL (slivers where the
  // target grazes a slab plane) that rounding pinches. Re-triangulate the pinched places from the
  // stored vertices (in double: a fraction of a second on a 100k-triangle target) ...
  double moved = 0;
  size_t replaced = 0;
  if (auto sealed = retriangulate_defects(as_stored(out), &moved, &replaced)) {
    print_note_ = "the STL's float rounding pinched the print at " + std::to_string(replaced) +
                  " faces: re-triangulated there, surface moved at most " + fmt_len(moved) + " mm";
    return *sealed;
  }
  // ... else collapse such needles and flip such caps in the exact print, from the gentlest
  // setting up, keeping a result only if it changes the volume by < 0.01% (seconds each).
  const double vol = volume_of(all);
  const struct {
    double cap_deg, needle, length;
  } steps[] = {{179.99, 1e3, 1e-5}, {179.9, 1e3, 1e-4}, {178, 100, 1e-3}};
  for (const auto& st : steps) {
    ESM fixed = all;
    PMP::experimental::remove_almost_degenerate_faces(fixed, std::cos(st.cap_deg * CGAL_PI / 180.0), st.needle,
                                                      st.length);
    const double change = std::abs(volume_of(fixed) - vol) / std::abs(vol);
    if (change > 1e-4) continue;
    Mesh m = wrap(std::move(fixed)).mesh();
    if (analyze(as_stored(m)).closed_manifold()) {
      print_note_ =
          "the STL's float rounding pinched the print: needles and caps of the exact print removed "
          "(volume changed by " +
          fmt_len(100 * change) + " %)";
      return m;
    }
  }
  return out;  // the caller reports what is wrong with it
}

}  // namespace popup90
