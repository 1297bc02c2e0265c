#include "popup90/geom/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <numeric>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"

namespace popup90 {

namespace {

struct VecKey {
  size_t operator()(const Vec3& v) const {
    size_t h = 0;
    for (double c : {v.x, v.y, v.z}) {
      uint64_t b;
      std::memcpy(&b, &c, 8);
      h = (h ^ b) * 1099511628211ull;
    }
    return h;
  }
};

class Welder {
 public:
  explicit Welder(Mesh& m) : m_(m) {}
  uint32_t add(const Vec3& v) {
    const Vec3 k(v.x == 0 ? 0.0 : v.x, v.y == 0 ? 0.0 : v.y, v.z == 0 ? 0.0 : v.z);  // -0 == 0
    auto [it, fresh] = idx_.emplace(k, static_cast<uint32_t>(m_.vertices.size()));
    if (fresh) m_.vertices.push_back(k);
    return it->second;
  }

 private:
  Mesh& m_;
  std::unordered_map<Vec3, uint32_t, VecKey> idx_;
};

}  // namespace

Mesh read_stl(const std::string& path) {
  const std::string data = read_text_file(path);
  Mesh m;
  Welder w(m);
  auto finite = [&](const Vec3& v) {
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      throw Error(path + ": STL has a non-finite vertex coordinate");
  };
  if (data.size() >= 84) {
    uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    if (data.size() == 84 + 50ull * n) {
      m.triangles.reserve(n);
      for (uint32_t i = 0; i < n; ++i) {
        const char* p = data.data() + 84 + 50ull * i + 12;
        std::array<uint32_t, 3> t{};
        for (int k = 0; k < 3; ++k) {
          float f[3];
          std::memcpy(f, p + 12 * k, 12);
          const Vec3 v(f[0], f[1], f[2]);
          finite(v);
          t[k] = w.add(v);
        }
        m.triangles.push_back(t);
      }
      return m;
    }
  }
  // ASCII, unless it only starts like it: binary STL headers often begin with "solid" too, and
  // then a wrong triangle count must be said as such (text has no NUL bytes).
  const bool text = data.compare(0, 5, "solid") == 0 && data.find('\0', 0) == std::string::npos;
  if (!text) {
    if (data.size() < 84)
      throw Error(path + ": not an STL file (" + std::to_string(data.size()) +
                  " bytes, no 'solid' and shorter than a binary STL header)");
    uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    throw Error(path + ": binary STL header says " + std::to_string(n) + " triangles (" +
                std::to_string(84 + 50ull * n) + " bytes) but the file has " + std::to_string(data.size()) +
                " bytes: truncated, or not an STL file");
  }
  std::istringstream in(data);
  std::string tok;
  std::vector<uint32_t> cur;
  while (in >> tok) {
    if (tok == "vertex") {
      Vec3 v;
      for (int k = 0; k < 3; ++k) {
        std::string num;
        char* end = nullptr;
        if (!(in >> num) || (v[k] = std::strtod(num.c_str(), &end), end != num.c_str() + num.size()))
          throw Error(path + ": malformed ASCII STL vertex (facet " + std::to_string(m.triangles.size() + 1) + ")");
      }
      finite(v);
      cur.push_back(w.add(v));
    } else if (tok == "endloop") {
      if (cur.size() != 3) throw Error(path + ": ASCII STL facet without exactly 3 vertices");
      m.triangles.push_back({cur[0], cur[1], cur[2]});
      cur.clear();
    }
  }
  return m;
}

namespace {
// Rounds to float and back. Through a volatile: GCC 12 at -O3 folded a plain
// static_cast<float> inside glm's dvec3 constructor away.
double as_float(double x) {
  volatile float f = static_cast<float>(x);
  return f;
}
}  // namespace

Mesh as_stored(const Mesh& m) {
  Mesh out;
  Welder w(out);
  for (const auto& t : m.triangles) {
    std::array<uint32_t, 3> r{};
    for (int k = 0; k < 3; ++k) {
      const Vec3& v = m.vertices[t[k]];
      r[k] = w.add(Vec3(as_float(v.x), as_float(v.y), as_float(v.z)));
    }
    if (r[0] != r[1] && r[1] != r[2] && r[0] != r[2]) out.triangles.push_back(r);
  }
  // Canonical order (vertices by coordinates, each triangle from its smallest vertex, triangles
  // sorted): the same solid gives the same bytes whatever order an engine produced it in.
  std::vector<uint32_t> order(out.vertices.size()), rank(out.vertices.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    const Vec3 &p = out.vertices[a], &q = out.vertices[b];
    return std::tie(p.x, p.y, p.z) < std::tie(q.x, q.y, q.z);
  });
  Mesh c;
  c.vertices.reserve(order.size());
  for (uint32_t i = 0; i < order.size(); ++i) rank[order[i]] = i, c.vertices.push_back(out.vertices[order[i]]);
  c.triangles.reserve(out.triangles.size());
  for (const auto& t : out.triangles) {
    std::array<uint32_t, 3> r{rank[t[0]], rank[t[1]], rank[t[2]]};
    std::rotate(r.begin(), std::min_element(r.begin(), r.end()), r.end());  // keeps the orientation
    c.triangles.push_back(r);
  }
  std::sort(c.triangles.begin(), c.triangles.end());
  return c;
}

void write_stl_binary(const std::string& path, const Mesh& m) {
  std::string out(84 + 50 * m.triangles.size(), '\0');
  const char header[] = "popup90 binary STL";
  std::memcpy(out.data(), header, sizeof header - 1);
  const uint32_t n = static_cast<uint32_t>(m.triangles.size());
  std::memcpy(out.data() + 80, &n, 4);
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& t = m.triangles[i];
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    Vec3 nrm = glm::cross(b - a, c - a);
    const double len = glm::length(nrm);
    if (len > 0) nrm /= len;
    float f[12] = {float(nrm.x), float(nrm.y), float(nrm.z)};
    for (int k = 0; k < 3; ++k) {
      const Vec3& v = m.vertices[t[k]];
      f[3 + 3 * k] = float(v.x), f[4 + 3 * k] = float(v.y), f[5 + 3 * k] = float(v.z);
    }
    std::memcpy(out.data() + 84 + 50 * i, f, 48);
  }
  write_file_atomic(path, out);
}

std::string MeshReport::summary() const {
  std::ostringstream o;
  o << triangles << " triangles, " << components << " component" << (components == 1 ? "" : "s") << ", volume "
    << fmt_len(volume) << " mm3";
  if (!closed_manifold())
    o << "; NOT a closed manifold: " << boundary_edges << " boundary edges, " << nonmanifold_edges
      << " non-manifold edges, " << misoriented_edges << " misoriented edges, " << nonmanifold_vertices
      << " non-manifold vertices";
  return o.str();
}

MeshReport analyze(const Mesh& m) {
  MeshReport r;
  r.vertices = m.vertices.size();
  r.triangles = m.triangles.size();
  if (!m.vertices.empty()) {
    r.bbox.min = r.bbox.max = m.vertices[0];
    for (const auto& v : m.vertices) r.bbox.min = glm::min(r.bbox.min, v), r.bbox.max = glm::max(r.bbox.max, v);
  }
  // Directed edge uses, as sorted keys (a map per edge is slow on large meshes).
  std::vector<uint64_t> directed;
  directed.reserve(3 * m.triangles.size());
  std::vector<uint32_t> parent(m.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto key = [](uint32_t a, uint32_t b) { return (uint64_t(a) << 32) | b; };
  for (const auto& t : m.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      r.degenerate_triangles++;
      continue;
    }
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    r.volume += glm::dot(a, glm::cross(b, c)) / 6.0;
    for (int k = 0; k < 3; ++k) {
      directed.push_back(key(t[k], t[(k + 1) % 3]));
      parent[find(t[k])] = find(t[(k + 1) % 3]);
    }
  }
  std::sort(directed.begin(), directed.end());
  auto uses_of = [&](uint64_t k) {
    const auto [lo, hi] = std::equal_range(directed.begin(), directed.end(), k);
    return static_cast<int>(hi - lo);
  };
  for (size_t i = 0; i < directed.size();) {
    size_t j = i;
    while (j < directed.size() && directed[j] == directed[i]) ++j;
    const uint32_t a = uint32_t(directed[i] >> 32), b = uint32_t(directed[i] & 0xffffffffu);
    const int fwd = static_cast<int>(j - i), bwd = uses_of(key(b, a));
    i = j;
    if (a > b && bwd > 0) continue;  // counted from the other side
    const int uses = fwd + bwd;
    if (uses == 1)
      r.boundary_edges++;
    else if (uses > 2)
      r.nonmanifold_edges++;
    else if (fwd != 1 || bwd != 1)
      r.misoriented_edges++;
  }
  // Vertex fans: triangles around a vertex must form one edge-connected fan.
  std::vector<std::vector<uint32_t>> around(m.vertices.size());
  for (uint32_t i = 0; i < m.triangles.size(); ++i)
    for (uint32_t v : m.triangles[i]) around[v].push_back(i);
  std::vector<int> p;
  std::vector<std::pair<uint32_t, int>> by_other;  // other vertex -> first triangle seen with it
  for (uint32_t v = 0; v < around.size(); ++v) {
    const auto& ts = around[v];
    if (ts.empty()) continue;
    // Union triangles sharing an edge through v (i.e. another common vertex).
    p.resize(ts.size());
    std::iota(p.begin(), p.end(), 0);
    auto f = [&](int x) {
      while (p[x] != x) x = p[x] = p[p[x]];
      return x;
    };
    by_other.clear();
    for (size_t i = 0; i < ts.size(); ++i)
      for (uint32_t o : m.triangles[ts[i]]) {
        if (o == v) continue;
        auto it = std::find_if(by_other.begin(), by_other.end(), [&](const auto& e) { return e.first == o; });
        if (it == by_other.end())
          by_other.emplace_back(o, static_cast<int>(i));
        else
          p[f(static_cast<int>(i))] = f(it->second);
      }
    int fans = 0;
    for (size_t i = 0; i < ts.size(); ++i) fans += f(static_cast<int>(i)) == static_cast<int>(i);
    if (fans > 1) r.nonmanifold_vertices++;
  }
  std::vector<char> used(m.vertices.size(), 0);
  for (const auto& t : m.triangles)
    for (uint32_t v : t) used[v] = 1;
  for (uint32_t v = 0; v < m.vertices.size(); ++v)
    if (used[v] && find(v) == v) r.components++;
  return r;
}

std::vector<Mesh> split_components(const Mesh& m) {
  std::vector<uint32_t> parent(m.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : m.triangles) parent[find(t[0])] = find(t[1]), parent[find(t[1])] = find(t[2]);
  std::vector<int> piece_of_root(m.vertices.size(), -1);
  std::vector<uint32_t> local(m.vertices.size(), UINT32_MAX);
  std::vector<Mesh> out;
  for (const auto& t : m.triangles) {
    int& piece = piece_of_root[find(t[0])];
    if (piece < 0) piece = static_cast<int>(out.size()), out.emplace_back();
    Mesh& pm = out[piece];
    std::array<uint32_t, 3> lt;
    for (int k = 0; k < 3; ++k) {
      if (local[t[k]] == UINT32_MAX)
        local[t[k]] = static_cast<uint32_t>(pm.vertices.size()), pm.vertices.push_back(m.vertices[t[k]]);
      lt[k] = local[t[k]];
    }
    pm.triangles.push_back(lt);
  }
  return out;
}

namespace {
// One ray against one triangle: the z of the hit and the side it crosses (+1 enters, -1 leaves).
bool ray_hit(const Mesh& m, const std::array<uint32_t, 3>& t, double x, double y, double* z, int* side) {
  const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
  const double d = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);  // 2 x signed xy area
  if (d == 0) return false;                                                // vertical triangle: the ray grazes it
  const double l1 = ((x - a.x) * (c.y - a.y) - (c.x - a.x) * (y - a.y)) / d;
  const double l2 = ((b.x - a.x) * (y - a.y) - (x - a.x) * (b.y - a.y)) / d;
  if (l1 < 0 || l2 < 0 || l1 + l2 > 1) return false;
  *z = a.z + l1 * (b.z - a.z) + l2 * (c.z - a.z);
  *side = d > 0 ? -1 : +1;  // d > 0: the face looks up, the ray leaves the solid
  return true;
}

std::vector<std::pair<double, double>> intervals_of(std::vector<std::pair<double, int>>& hits) {
  std::sort(hits.begin(), hits.end());
  hits.erase(std::unique(hits.begin(), hits.end(),
                         [](const auto& p, const auto& q) {
                           return p.second == q.second && std::abs(p.first - q.first) < 1e-9;
                         }),
             hits.end());
  std::vector<std::pair<double, double>> out;
  int depth = 0;
  double start = 0;
  for (const auto& [z, s] : hits) {
    if (depth == 0 && s > 0) start = z;
    depth += s;
    if (depth == 0 && s < 0) out.emplace_back(start, z);
  }
  return out;
}

// Triangles bucketed by the xy cells of a grid, for many vertical rays.
class ColumnIndex {
 public:
  ColumnIndex(const Mesh& m, double x0, double y0, double h, size_t nx, size_t ny)
      : m_(m), x0_(x0), y0_(y0), h_(h), nx_(nx), ny_(ny), cells_(nx * ny) {
    for (uint32_t i = 0; i < m.triangles.size(); ++i) {
      const auto& t = m.triangles[i];
      double lx = 1e300, hx = -1e300, ly = 1e300, hy = -1e300;
      for (uint32_t v : t) {
        lx = std::min(lx, m.vertices[v].x), hx = std::max(hx, m.vertices[v].x);
        ly = std::min(ly, m.vertices[v].y), hy = std::max(hy, m.vertices[v].y);
      }
      for (size_t ix = cell(lx, x0, nx); ix <= cell(hx, x0, nx); ++ix)
        for (size_t iy = cell(ly, y0, ny); iy <= cell(hy, y0, ny); ++iy) cells_[ix * ny + iy].push_back(i);
    }
  }
  std::vector<std::pair<double, double>> column(size_t ix, size_t iy) const {
    return at(x0_ + (ix + 0.5) * h_, y0_ + (iy + 0.5) * h_, ix, iy);
  }
  // Any line: its cell holds every triangle whose extent contains (x, y) (the same floor).
  std::vector<std::pair<double, double>> at(double x, double y) const {
    return at(x, y, cell(x, x0_, nx_), cell(y, y0_, ny_));
  }

 private:
  size_t cell(double v, double v0, size_t n) const {
    return static_cast<size_t>(std::clamp(std::floor((v - v0) / h_), 0.0, double(n - 1)));
  }
  std::vector<std::pair<double, double>> at(double x, double y, size_t ix, size_t iy) const {
    std::vector<std::pair<double, int>> hits;
    double z;
    int side;
    for (uint32_t i : cells_[ix * ny_ + iy])
      if (ray_hit(m_, m_.triangles[i], x, y, &z, &side)) hits.emplace_back(z, side);
    return intervals_of(hits);
  }

  const Mesh& m_;
  double x0_, y0_, h_;
  size_t nx_, ny_;
  std::vector<std::vector<uint32_t>> cells_;
};

size_t voxels_in(const std::vector<std::pair<double, double>>& iv, double z0, double h, size_t nz,
                 std::vector<char>& col) {
  std::fill(col.begin(), col.end(), 0);
  size_t n = 0;
  for (auto [a, b] : iv) {
    const long k0 = std::max(0L, static_cast<long>(std::ceil((a - z0) / h - 0.5)));
    const long k1 = std::min(static_cast<long>(nz) - 1, static_cast<long>(std::floor((b - z0) / h - 0.5)));
    for (long k = k0; k <= k1; ++k) n += !col[k], col[k] = 1;
  }
  return n;
}
}  // namespace

Box3 vertex_bounds(const Mesh& m) {
  Box3 b{Vec3(1e300), Vec3(-1e300)};
  for (const auto& v : m.vertices) b.min = glm::min(b.min, v), b.max = glm::max(b.max, v);
  return b;
}

VoxelGrid voxelize(const Mesh& m, const Vec3& origin, double h, size_t nx, size_t ny, size_t nz) {
  VoxelGrid g{origin, h, nx, ny, nz, std::vector<uint8_t>(nx * ny * nz, 0)};
  const ColumnIndex index(m, origin.x, origin.y, h, nx, ny);
  std::vector<char> col(nz);
  for (size_t ix = 0; ix < nx; ++ix)
    for (size_t iy = 0; iy < ny; ++iy) {
      voxels_in(index.column(ix, iy), origin.z, h, nz, col);
      std::copy(col.begin(), col.end(), g.full.begin() + static_cast<long>((ix * ny + iy) * nz));
    }
  return g;
}

VoxelCompare voxel_compare(const Mesh& a, const Mesh& b, double h) {
  const Box3 ba = analyze(a).bbox, bb = analyze(b).bbox;
  const Vec3 lo = glm::min(ba.min, bb.min) - Vec3(h), hi = glm::max(ba.max, bb.max) + Vec3(h);
  const size_t nx = static_cast<size_t>((hi.x - lo.x) / h) + 1, ny = static_cast<size_t>((hi.y - lo.y) / h) + 1;
  const size_t nz = static_cast<size_t>((hi.z - lo.z) / h) + 1;
  const ColumnIndex ia(a, lo.x, lo.y, h, nx, ny), ib(b, lo.x, lo.y, h, nx, ny);
  VoxelCompare r;
  std::vector<char> ca(nz), cb(nz);
  for (size_t ix = 0; ix < nx; ++ix)
    for (size_t iy = 0; iy < ny; ++iy) {
      r.a += voxels_in(ia.column(ix, iy), lo.z, h, nz, ca);
      r.b += voxels_in(ib.column(ix, iy), lo.z, h, nz, cb);
      for (size_t k = 0; k < nz; ++k) r.both += ca[k] && cb[k];
    }
  const size_t uni = r.a + r.b - r.both;
  r.iou = uni ? double(r.both) / double(uni) : 1.0;
  return r;
}

namespace {
using Intervals = std::vector<std::pair<double, double>>;
Intervals clip_merge(Intervals iv, double z0, double z1) {
  std::sort(iv.begin(), iv.end());
  Intervals out;
  for (auto [a, b] : iv) {
    a = std::max(a, z0), b = std::min(b, z1);
    if (b <= a) continue;
    if (!out.empty() && a <= out.back().second)
      out.back().second = std::max(out.back().second, b);
    else
      out.emplace_back(a, b);
  }
  return out;
}
double length(const Intervals& iv) {
  double l = 0;
  for (auto [a, b] : iv) l += b - a;
  return l;
}
double overlap(const Intervals& p, const Intervals& q) {  // both merged and sorted
  double l = 0;
  for (size_t i = 0, j = 0; i < p.size() && j < q.size();) {
    l += std::max(0.0, std::min(p[i].second, q[j].second) - std::max(p[i].first, q[j].first));
    (p[i].second < q[j].second ? i : j)++;
  }
  return l;
}
}  // namespace

OverlapVolumes overlap_volumes(const std::vector<const Mesh*>& a, const Mesh& b, const Box3& box, double h) {
  const size_t nx = std::max<size_t>(1, static_cast<size_t>(std::ceil((box.max.x - box.min.x) / h)));
  const size_t ny = std::max<size_t>(1, static_cast<size_t>(std::ceil((box.max.y - box.min.y) / h)));
  std::vector<ColumnIndex> ia;
  for (const Mesh* m : a) ia.emplace_back(*m, box.min.x, box.min.y, h, nx, ny);
  const ColumnIndex ib(b, box.min.x, box.min.y, h, nx, ny);
  OverlapVolumes r;
  for (size_t ix = 0; ix < nx; ++ix)
    for (size_t iy = 0; iy < ny; ++iy) {
      if (box.min.x + (ix + 0.5) * h > box.max.x || box.min.y + (iy + 0.5) * h > box.max.y) continue;
      Intervals ua;
      for (const auto& c : ia) {
        const auto iv = c.column(ix, iy);
        ua.insert(ua.end(), iv.begin(), iv.end());
      }
      ua = clip_merge(std::move(ua), box.min.z, box.max.z);
      const Intervals ub = clip_merge(ib.column(ix, iy), box.min.z, box.max.z);
      r.a += length(ua), r.b += length(ub), r.both += overlap(ua, ub);
    }
  r.a *= h * h, r.b *= h * h, r.both *= h * h;
  return r;
}

struct ZRays::Index {
  ColumnIndex columns;
};

ZRays::ZRays(const Mesh& m) {
  const Box3 b = vertex_bounds(m);
  const double w = std::max(b.max.x - b.min.x, 1e-9), d = std::max(b.max.y - b.min.y, 1e-9);
  // About four triangles' extents per cell.
  const double h = std::max(std::sqrt(w * d / std::max<size_t>(1, m.triangles.size()) * 4), 1e-6);
  const size_t nx = std::min<size_t>(4096, size_t(w / h) + 1), ny = std::min<size_t>(4096, size_t(d / h) + 1);
  index_ = std::make_shared<const Index>(Index{ColumnIndex(m, b.min.x, b.min.y, std::max(w / nx, d / ny), nx, ny)});
}

std::vector<std::pair<double, double>> ZRays::at(double x, double y) const { return index_->columns.at(x, y); }

std::vector<std::pair<double, double>> z_intervals(const Mesh& m, double x, double y) {
  std::vector<std::pair<double, int>> hits;
  double z;
  int side;
  for (const auto& t : m.triangles)
    if (ray_hit(m, t, x, y, &z, &side)) hits.emplace_back(z, side);
  return intervals_of(hits);
}

}  // namespace popup90
