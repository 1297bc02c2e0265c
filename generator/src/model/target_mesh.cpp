// CGAL translation unit #1 (inexact kernel; the exact one for autorefinement only): mesh files in
// (STL and OFF by popup90's own readers), checks, repairs (SPEC §7).
#include "popup90/model/target_mesh.hpp"

#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/alpha_wrap_3.h>

#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"
#include "popup90/geom/mesh_3mf.hpp"

namespace popup90 {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SM = CGAL::Surface_mesh<K::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace fs = std::filesystem;
}  // namespace

namespace {

size_t border_edges(const SM& sm) {
  size_t n = 0;
  for (auto h : sm.halfedges()) n += sm.is_border(h);
  return n;
}

size_t crossing_pairs(const SM& sm) {
  std::vector<std::pair<SM::Face_index, SM::Face_index>> pairs;
  PMP::self_intersections(sm.faces(), sm, std::back_inserter(pairs));
  return pairs.size();
}

bool sound(const SM& sm) { return sm.number_of_faces() > 0 && CGAL::is_closed(sm) && crossing_pairs(sm) == 0; }

// Holes filled (triangulated and refined); the mesh as it was when one cannot be filled.
size_t fill_holes(SM& sm) {
  std::vector<SM::Halfedge_index> cycles;
  PMP::extract_boundary_cycles(sm, std::back_inserter(cycles));
  SM filled = sm;
  size_t n = 0;
  for (auto h : cycles) {
    std::vector<SM::Face_index> faces;
    std::vector<SM::Vertex_index> vertices;
    PMP::triangulate_and_refine_hole(filled, h, std::back_inserter(faces), std::back_inserter(vertices));
    if (faces.empty()) return 0;
    n++;
  }
  sm = std::move(filled);
  return n;
}

double diagonal(const SM& m) {
  const CGAL::Bbox_3 b = PMP::bbox(m);
  return std::hypot(b.xmax() - b.xmin(), b.ymax() - b.ymin(), b.zmax() - b.zmin());
}

bool same_extent(const SM& a, const SM& b, double tol) {
  const CGAL::Bbox_3 p = PMP::bbox(a), q = PMP::bbox(b);
  for (int i = 0; i < 3; ++i)
    if (std::abs(p.min(i) - q.min(i)) > tol || std::abs(p.max(i) - q.max(i)) > tol) return false;
  return true;
}

// The triangles of a mesh as raw numbers (points, then corner indices), to pass between processes.
std::vector<double> flat_of(const SM& m) {
  std::vector<double> out{static_cast<double>(m.number_of_vertices()), static_cast<double>(m.number_of_faces())};
  std::vector<uint32_t> idx(m.number_of_vertices() + m.number_of_removed_vertices());
  uint32_t n = 0;
  for (auto v : m.vertices()) {
    idx[v.idx()] = n++;
    out.insert(out.end(), {m.point(v).x(), m.point(v).y(), m.point(v).z()});
  }
  for (auto f : m.faces())
    for (auto v : CGAL::vertices_around_face(m.halfedge(f), m)) out.push_back(idx[v.idx()]);
  return out;
}
std::optional<SM> mesh_of_flat(const std::vector<double>& in) {
  if (in.size() < 2) return {};
  const auto nv = static_cast<size_t>(in[0]), nf = static_cast<size_t>(in[1]);
  if (in.size() != 2 + 3 * nv + 3 * nf) return {};
  SM m;
  std::vector<SM::Vertex_index> vs;
  for (size_t i = 0; i < nv; ++i) vs.push_back(m.add_vertex({in[2 + 3 * i], in[3 + 3 * i], in[4 + 3 * i]}));
  for (size_t f = 0; f < nf; ++f) {
    const double* c = &in[2 + 3 * nv + 3 * f];
    if (m.add_face(vs.at(static_cast<size_t>(c[0])), vs.at(static_cast<size_t>(c[1])),
                   vs.at(static_cast<size_t>(c[2]))) == SM::null_face())
      return {};
  }
  return m;
}

// Exact autorefinement (CGAL's corefinement of the mesh with itself, inner patches removed), in
// a child process: CGAL 5.5's autorefinement is experimental and crashes or runs for minutes on
// some meshes (diplodocus), which must cost a repair attempt, not popup90. True when the result,
// rounded to double, is closed, crosses itself nowhere and keeps the mesh's extent.
bool autorefine(SM& sm, double seconds) {
  int fd[2];
  if (::pipe(fd) != 0) return false;
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return ::close(fd[0]), ::close(fd[1]), false;
  if (pid == 0) {
    // Not popup90's interrupt cleanup (its temporaries are the parent's): dies with the parent.
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) std::signal(sig, SIG_DFL);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    ::close(fd[0]);
    using EK = CGAL::Exact_predicates_exact_constructions_kernel;
    CGAL::Surface_mesh<EK::Point_3> e;
    CGAL::copy_face_graph(sm, e);
    int rc = 1;
    try {
      if (PMP::experimental::autorefine_and_remove_self_intersections(e)) {
        SM back;
        CGAL::copy_face_graph(e, back);
        const std::vector<double> out = flat_of(back);
        const char* p = reinterpret_cast<const char*>(out.data());
        size_t left = out.size() * sizeof(double);
        while (left > 0) {
          const ssize_t w = ::write(fd[1], p, left);
          if (w <= 0) ::_exit(1);
          p += w, left -= static_cast<size_t>(w);
        }
        rc = 0;
      }
    } catch (...) {}
    ::_exit(rc);
  }
  ::close(fd[1]);
  std::vector<char> got;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  bool timed_out = false;
  for (char buf[65536];;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd pf{fd[0], POLLIN, 0};
    if (::poll(&pf, 1, static_cast<int>(left.count())) <= 0) continue;
    const ssize_t r = ::read(fd[0], buf, sizeof buf);
    if (r <= 0) break;
    got.insert(got.end(), buf, buf + r);
  }
  ::close(fd[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  if (timed_out || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || got.size() % sizeof(double)) return false;
  std::vector<double> flat(got.size() / sizeof(double));
  std::memcpy(flat.data(), got.data(), got.size());
  std::optional<SM> back = mesh_of_flat(flat);
  if (!back || !sound(*back) || !same_extent(*back, sm, 1e-6 * diagonal(sm))) return false;
  sm = std::move(*back);
  return true;
}

// The largest distance from the repaired surface to the original one, sampled at the repaired
// surface's vertices and face centres (file units).
double distance_to(const SM& repaired, const SM& original) {
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_face_graph_triangle_primitive<SM>>>;
  Tree tree(faces(original).first, faces(original).second, original);
  tree.accelerate_distance_queries();
  double d2 = 0;
  for (auto v : repaired.vertices()) d2 = std::max(d2, tree.squared_distance(repaired.point(v)));
  for (auto f : repaired.faces()) {
    K::Vector_3 c(0, 0, 0);
    for (auto v : CGAL::vertices_around_face(repaired.halfedge(f), repaired)) c += repaired.point(v) - CGAL::ORIGIN;
    d2 = std::max(d2, tree.squared_distance(CGAL::ORIGIN + c / 3.0));
  }
  return std::sqrt(d2);
}

// The median edge length: the mesh's resolution, from which the wrap's alpha is chosen.
double median_edge(const SM& sm) {
  std::vector<double> len;
  for (auto e : sm.edges())
    len.push_back(std::sqrt(CGAL::squared_distance(sm.point(sm.vertex(e, 0)), sm.point(sm.vertex(e, 1)))));
  if (len.empty()) return 0;
  std::nth_element(len.begin(), len.begin() + len.size() / 2, len.end());
  return len[len.size() / 2];
}

constexpr double kWrapOffset = 0.2;  // mm (SPEC §7: at most 0.2 mm)
// mm: a repair that moves the surface further is refused. A patch is T (~2 mm) thick: the pop-up
// shows no detail finer than that, and a wrap bridges concavities narrower than its alpha.
constexpr double kMaxRepairMove = 2.0;

constexpr double kAutorefineSeconds = 20;

// An open or self-intersecting mesh made closed and intersection-free (SPEC §7), in the file's
// units (`scale`: mm per unit): holes filled, else exact autorefinement, else the 3D alpha wrap.
// Says which and how far it moved the surface; refuses when nothing yields a solid close to it.
void repair(SM& sm, double scale, TargetInfo& inf, const std::string& where, const std::string& was) {
  const SM original = sm;
  std::string how;
  bool filled = false;
  if (!CGAL::is_closed(sm)) {
    if (const size_t holes = fill_holes(sm); holes > 0 && CGAL::is_closed(sm)) {
      how = "filled " + std::to_string(holes) + " hole" + (holes == 1 ? "" : "s");
      filled = true;
      if (crossing_pairs(sm) > 0) {
        if (autorefine(sm, kAutorefineSeconds))
          how += ", then autorefined (exact)";
        else
          how.clear(), filled = false, sm = original;
      }
    }
  } else if (autorefine(sm, kAutorefineSeconds)) {
    how = "autorefined (exact)";
  }
  if (how.empty()) {
    // The wrap: alpha from the mesh's resolution (its median edge, within 1 to 2 mm: finer costs
    // seconds per step, coarser bridges concavities by more than the bound), offset 0.2 mm.
    const double alpha_mm = std::clamp(median_edge(original) * scale, 1.0, 2.0);
    SM wrap;
    CGAL::alpha_wrap_3(original, alpha_mm / scale, kWrapOffset / scale, wrap);
    if (!sound(wrap)) throw Error(where + ": " + was + ", and wrapping it did not give a closed mesh");
    // A sheet (or an open shell whose holes could not be filled) wraps to a skin 2 offsets thick.
    if (PMP::volume(wrap) < 3 * (kWrapOffset / scale) * PMP::area(original))
      throw Error(where + ": " + was + ", and it encloses no volume to repair (a sheet or an open shell): " +
                  "the wrap would be a skin " + fmt_len(2 * kWrapOffset) + " mm thick");
    sm = std::move(wrap);
    how = "wrapped (3D alpha wrap, alpha " + fmt_len(alpha_mm) + " mm, offset " + fmt_len(kWrapOffset) + " mm)";
  }
  // Filled holes are new surface, not moved surface: the distance is measured on the rest.
  const double moved = filled ? 0.0 : distance_to(sm, original) * scale;
  if (moved > kMaxRepairMove)
    throw Error(where + ": " + was + "; the repair (" + how + ") would move the surface by " + fmt_len(moved) +
                " mm (more than " + fmt_len(kMaxRepairMove) + " mm): repair it with a mesh tool");
  inf.repair = how;
  inf.repair_distance = moved;
  inf.repairs.push_back(was + ": " + how + (filled ? "" : ", surface moved at most " + fmt_len(moved) + " mm"));
}

// A fine target (a scan, a model exported at a high resolution) is simplified before anything
// else (issue 15, item 4): every boolean of the build and the print meets its triangles, whose
// count sets the time and memory, while a patch T thick on a 0.4 mm nozzle shows nothing of a
// detail below a tenth of a millimetre. Edge collapse with CGAL's Lindstrom-Turk cost and
// placement down to kSimplifyTo faces; the distance between the two surfaces is then measured
// both ways, and above kMaxSimplifyMove it is done again keeping twice as many faces (up to the
// original: no simplification). Measured on the 2-core machine: a 1M-triangle rippled torus
// 22 s, 0.009 mm; bunny00 Loop-refined to 300k, 7 s, 0.025 mm (shortest edge to its midpoint:
// 0.21 mm there; Lindstrom-Turk within CGAL's Bounded_distance_placement: 90 s on the torus).
constexpr size_t kSimplifyAbove = 200000;
constexpr size_t kSimplifyTo = 100000;
constexpr double kMaxSimplifyMove = 0.05;  // mm: half a 0.1 mm layer

void simplify(SM& sm, double scale, TargetInfo& inf) {
  namespace SMS = CGAL::Surface_mesh_simplification;
  const size_t before = sm.number_of_faces();
  for (size_t keep = kSimplifyTo; keep < before; keep *= 2) {
    SM s = sm;
    // A closed triangle mesh has 3/2 edges per face.
    SMS::edge_collapse(
        s, SMS::Count_stop_predicate<SM>(keep * 3 / 2),
        CGAL::parameters::get_cost(SMS::LindstromTurk_cost<SM>()).get_placement(SMS::LindstromTurk_placement<SM>()));
    s.collect_garbage();
    const double moved = std::max(distance_to(s, sm), distance_to(sm, s)) * scale;
    if (moved > kMaxSimplifyMove) continue;
    inf.repairs.push_back("simplified from " + std::to_string(before) + " to " + std::to_string(s.number_of_faces()) +
                          " triangles (finer than a print shows; the booleans' time grows with them), surface moved " +
                          "at most " + fmt_len(moved) + " mm");
    sm = std::move(s);
    return;
  }
}

// A polygon soup as read from a file: points and faces of 3 or more point indices.
struct Soup {
  std::vector<K::Point_3> points;
  std::vector<std::vector<std::size_t>> faces;
};

Soup soup_of(const Mesh& m) {
  Soup s;
  s.points.reserve(m.vertices.size());
  for (const auto& v : m.vertices) s.points.emplace_back(v.x, v.y, v.z);
  s.faces.reserve(m.triangles.size());
  for (const auto& t : m.triangles) s.faces.push_back({t[0], t[1], t[2]});
  return s;
}

// Text OFF, read by popup90 and never by CGAL's scanner: fuzzing found undefined behaviour there
// three times (negative indices cast to size_t; tests/bad/off_*.off). Header word ([ST][C][N]OFF),
// counts (vertices, faces, edges) as tokens, then one vertex (x y z, extra fields ignored) and one
// face (k i_1 .. i_k, colour ignored) per line; '#' starts a comment.
Soup read_off(const std::string& path, const std::string& where) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(where + ": cannot read the file");
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    if (auto h = l.find('#'); h != std::string::npos) l.erase(h);
    if (l.find_first_not_of(" \t\r\v\f") != std::string::npos) lines.push_back(l);
  }
  auto fail = [&](const std::string& m) -> void { throw Error(where + ": " + m); };
  size_t at = 0;
  std::istringstream line(lines.empty() ? "" : lines[0]);
  auto token = [&](std::string& t) {  // header and counts may span lines
    while (!(line >> t)) {
      if (++at >= lines.size()) return false;
      line.clear();
      line.str(lines[at]);
    }
    return true;
  };
  std::string word;
  if (!token(word)) fail("the file has no OFF header");
  const size_t off = word.size() >= 3 ? word.size() - 3 : 0;
  if (word.compare(off, 3, "OFF") != 0 || word.substr(0, off).find_first_not_of("STCN") != std::string::npos) {
    std::string shown;
    for (char c : word.substr(0, 12)) shown += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
    fail("not a text OFF file: header \"" + shown + "\" (popup90 reads OFF, COFF, NOFF, STOFF)");
  }
  long long count[3] = {0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    std::string t;
    size_t used = 0;
    if (!token(t)) {
      if (i == 2) break;  // the edge count may be missing
      fail("OFF file without vertex and face counts");
    }
    if (i == 0 && t == "BINARY") fail("binary OFF is not supported (write it as text OFF, STL, OBJ or PLY)");
    try {
      count[i] = std::stoll(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.size() || count[i] < 0 || count[i] > 100000000)
      fail("OFF header: " + quote_text(t, 20) + " is not a vertex, face or edge count");
  }
  const size_t nv = static_cast<size_t>(count[0]), nf = static_cast<size_t>(count[1]);
  std::string rest;
  if (line >> rest) fail("OFF header: unexpected " + quote_text(rest, 20) + " after the counts");
  ++at;
  if (lines.size() < at + nv + nf)
    fail("OFF file declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces but has " +
         std::to_string(lines.size() - at) + " lines of them: truncated");
  auto number = [&](std::istringstream& l, const std::string& what, double& v) {
    std::string t;
    char* end = nullptr;
    if (!(l >> t)) fail(what + ": fewer than 3 coordinates");
    v = std::strtod(t.c_str(), &end);
    if (end != t.c_str() + t.size() || !std::isfinite(v))
      fail(what + ": " + quote_text(t, 20) + " is not a finite coordinate");
  };
  Soup s;
  s.points.reserve(nv);
  for (size_t i = 0; i < nv; ++i) {
    std::istringstream l(lines[at + i]);
    double x, y, z;
    const std::string what = "OFF vertex " + std::to_string(i);
    number(l, what, x), number(l, what, y), number(l, what, z);
    s.points.emplace_back(x, y, z);
  }
  at += nv;
  s.faces.reserve(nf);
  for (size_t f = 0; f < nf; ++f) {
    std::istringstream l(lines[at + f]);
    const std::string what = "OFF face " + std::to_string(f);
    long long k = 0;
    if (!(l >> k) || k < 3 || k > 1000000) fail(what + " does not start with a vertex count >= 3");
    std::vector<std::size_t> face;
    for (long long i = 0; i < k; ++i) {
      std::string tok;
      long long idx = -1;
      size_t used = 0;
      if (!(l >> tok)) fail(what + " has fewer than " + std::to_string(k) + " indices");
      try {
        idx = std::stoll(tok, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != tok.size() || idx < 0 || idx >= count[0])
        fail(what + " has vertex index " + tok.substr(0, 20) + " (the file has " + std::to_string(nv) + " vertices)");
      face.push_back(static_cast<std::size_t>(idx));
    }
    s.faces.push_back(std::move(face));
  }
  return s;
}

// A soup made a mesh as CGAL's readers do: directly when it is one, else repaired and oriented.
bool mesh_of(Soup& s, SM& sm) {
  if (!PMP::is_polygon_soup_a_polygon_mesh(s.faces)) {
    PMP::repair_polygon_soup(s.points, s.faces);
    PMP::orient_polygon_soup(s.points, s.faces);
  }
  PMP::polygon_soup_to_polygon_mesh(s.points, s.faces, sm);
  return sm.number_of_faces() > 0 && sm.is_valid(false);
}

}  // namespace

glm::dmat3 target_rotation(const Target& t) {
  auto about = [](int axis, double deg) {
    const double a = deg * M_PI / 180, c = std::cos(a), s = std::sin(a);
    glm::dmat3 r(1.0);  // column-major: r[col][row]
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;
    r[i][i] = c, r[j][i] = -s, r[i][j] = s, r[j][j] = c;
    return r;
  };
  return about(2, t.rotate[2]) * about(1, t.rotate[1]) * about(0, t.rotate[0]);
}

Vec3 up_to_z(const std::string& up, const Vec3& p) {
  // Rotations (no mirror) taking the named axis to +z; y up is the prototype's frame.
  if (up == "y") return {p.x, -p.z, p.y};
  if (up == "-y") return {p.x, p.z, -p.y};
  if (up == "x") return {-p.z, p.y, p.x};
  if (up == "-x") return {p.z, p.y, -p.x};
  if (up == "-z") return {p.x, -p.y, -p.z};
  return p;
}

std::string target_path(const Design& d) {
  if (!d.target) throw Error("internal: target_path on a design without target");
  fs::path p(d.target->file);
  // Beside the design file itself: a design opened through a symbolic link finds its own target.
  if (p.is_relative()) p = fs::path(resolve_links(d.source_path)).parent_path() / p;
  return p.lexically_normal().string();
}

namespace {
// The rigid part of a target's placement: target.rotate about the mesh's bounding-box centre, then
// its up axis to +z (scale and translate follow). No rotation leaves the coordinates untouched.
struct Orientation {
  Orientation(const Target& t, const SM& sm) : up(t.up), turn(target_rotation(t)) {
    const CGAL::Bbox_3 b = PMP::bbox(sm);
    centre = Vec3((b.xmin() + b.xmax()) / 2, (b.ymin() + b.ymax()) / 2, (b.zmin() + b.zmax()) / 2);
    turned = t.rotate != std::array<double, 3>{0, 0, 0};
  }
  Vec3 operator()(const K::Point_3& q) const {
    Vec3 r(q.x(), q.y(), q.z());
    if (turned) r = turn * (r - centre) + centre;
    return up_to_z(up, r);
  }
  std::string up;
  glm::dmat3 turn;
  Vec3 centre;
  bool turned = false;
};
}  // namespace

// The mesh of the design's target file as read (no repair, no placement); `inf` gets its path.
SM read_mesh(const Design& d, TargetInfo& inf) {
  const std::string path = target_path(d);
  const fs::path p(path);
  const std::string where = d.source_path + ": target.file: " + path;
  std::error_code ec;
  if (const std::string why = file_problem(path); !why.empty()) throw Error(where + ": " + why);
  const std::string ext = p.extension().string();
  if (ext != ".stl" && ext != ".STL" && ext != ".off" && ext != ".OFF" && ext != ".obj" && ext != ".OBJ" &&
      ext != ".ply" && ext != ".PLY" && ext != ".3mf" && ext != ".3MF")
    throw Error(where + ": unsupported format " + quote_text(ext) + " (STL, OFF, OBJ, PLY or 3MF)");
  if (fs::file_size(p, ec) == 0) throw Error(where + ": the file is empty");

  inf = TargetInfo{};
  inf.path = path;
  // STL and OFF go through popup90's own readers: they say what is wrong with a broken file
  // (truncated, a count that disagrees with the size, non-finite coordinates, bad indices).
  std::optional<Soup> soup;
  if (ext == ".stl" || ext == ".STL") {
    try {
      soup = soup_of(read_stl(path));
    } catch (const Error& e) {
      throw Error(d.source_path + ": target.file: " + e.what());
    }
  } else if (ext == ".off" || ext == ".OFF") {
    soup = read_off(path, where);
  } else if (ext == ".3mf" || ext == ".3MF") {
    try {
      soup = soup_of(read_3mf(path));
    } catch (const Error& e) {
      throw Error(d.source_path + ": target.file: " + e.what());
    }
  }
  // Counted as read: STL and OFF before a mesh is built of them, OBJ and PLY after.
  auto limit = [&](size_t n) {
    if (n > kMaxTargetTriangles)
      throw Error(where + ": the mesh has " + std::to_string(n) + " faces, more than popup90's limit of " +
                  std::to_string(kMaxTargetTriangles) + " (popup90 simplifies a finer target itself, to about " +
                  std::to_string(kSimplifyTo) +
                  " triangles, but reading more takes more time and memory than it allows): simplify it first, "
                  "e.g. with a mesh decimation tool (a pop-up keeps only what its patches reach)");
  };
  SM sm;
  bool ok = false;
  if (soup) {
    limit(soup->faces.size());
    if (soup->faces.empty()) throw Error(where + ": the mesh has no faces");
    ok = mesh_of(*soup, sm);
    soup.reset();
  } else {
    // OBJ and PLY: CGAL's plain reader first (fast), the repairing one for soups it cannot make a mesh of.
    try {
      ok = CGAL::IO::read_polygon_mesh(path, sm, CGAL::parameters::verbose(false)) && sm.number_of_faces() > 0 &&
           sm.is_valid(false);
      if (!ok) {
        sm.clear();
        ok = PMP::IO::read_polygon_mesh(path, sm, CGAL::parameters::verbose(false));
      }
    } catch (const std::exception& e) {
      throw Error(where + ": cannot read the mesh: " + e.what());
    }
  }
  if (!ok) throw Error(where + ": cannot read the mesh (malformed file or not a polygon mesh)");
  if (sm.number_of_faces() == 0) throw Error(where + ": the mesh has no faces");
  limit(sm.number_of_faces());
  for (auto v : sm.vertices()) {
    const auto& q = sm.point(v);
    if (!std::isfinite(q.x()) || !std::isfinite(q.y()) || !std::isfinite(q.z()))
      throw Error(where + ": the mesh has a non-finite vertex coordinate");
  }
  return sm;
}

// The mesh as read and repaired, before it is placed: what it is depends on the file, the scale
// (the repairs' tolerances) and whether to repair, not on the placement, so one process reads
// and repairs a file once (auto places it 24 ways; a wrap of a dirty mesh takes seconds).
SM repaired_mesh(const Design& d, TargetInfo& inf) {
  struct Cached {
    std::string key;
    SM sm;
    TargetInfo inf;
  };
  static Cached cache;
  static std::mutex m;  // for a library user on threads
  const Target& t = *d.target;
  std::string key;
  {
    // The file's content, not its name and time: a test may write another mesh of the same size
    // in the same clock tick.
    const std::string path = target_path(d);
    std::error_code ec;
    // Only a regular file is read here (a FIFO or a device is refused by read_mesh, unread).
    const bool regular = fs::is_regular_file(path, ec) && file_problem(path).empty();
    std::ifstream in;
    if (regular) in.open(path, std::ios::binary);
    std::ostringstream bytes;
    if (regular) bytes << in.rdbuf();
    if (regular && in)
      key = path + "|" + std::to_string(std::hash<std::string>{}(bytes.str())) + "|" +
            std::to_string(bytes.str().size()) + "|" + fmt_len(t.scale) + "|" + (t.repair ? "1" : "0");
  }
  {
    const std::lock_guard<std::mutex> lock(m);
    if (!key.empty() && key == cache.key) {
      inf = cache.inf;
      return cache.sm;
    }
  }
  SM sm = read_mesh(d, inf);
  const std::string where = d.source_path + ": target.file: " + inf.path;
  if (!CGAL::is_triangle_mesh(sm)) {
    PMP::triangulate_faces(sm);
    inf.repairs.push_back("triangulated polygonal faces");
  }
  // Faces of three points on a line bound nothing (and CGAL's alpha wrap crashes on a mesh of
  // only such faces): a mesh of nothing else is no surface to repair.
  if (std::all_of(sm.faces().begin(), sm.faces().end(),
                  [&](SM::Face_index f) { return PMP::is_degenerate_triangle_face(f, sm); }))
    throw Error(where + ": every one of its " + std::to_string(sm.number_of_faces()) +
                " faces is degenerate (its corners on a line): the mesh has no surface, so it bounds no volume");
  if (!CGAL::is_closed(sm)) {
    PMP::stitch_borders(sm);
    if (CGAL::is_closed(sm)) inf.repairs.push_back("stitched duplicated border edges");
  }
  if (sm.number_of_faces() > kSimplifyAbove) simplify(sm, t.scale, inf);
  // Open or crossing itself: repaired unless the design says not to.
  if (const size_t boundary = border_edges(sm); boundary > 0) {
    const std::string was = "the mesh is not closed: " + std::to_string(boundary) + " boundary edges";
    if (!t.repair)
      throw Error(where + ": " + was + " (holes must be filled before it can bound a volume; popup90 repairs it " +
                  "unless told not to: target.repair false, init --no-repair)");
    repair(sm, t.scale, inf, where, was);
  } else if (const size_t pairs = crossing_pairs(sm); pairs > 0) {
    const std::string was = "the mesh intersects itself: " + std::to_string(pairs) + " pairs of faces cross";
    if (!t.repair)
      throw Error(where + ": " + was +
                  " (popup90 repairs it unless told not to: target.repair false, init --no-repair)");
    repair(sm, t.scale, inf, where, was);
  }
  // Shells inside other shells (internal cavities, and solids inside them or inside another
  // solid) are removed: a pop-up shows the outside of the model, and nested shells make the
  // booleans fail or run for minutes.
  {
    auto cc = sm.add_property_map<SM::Face_index, std::size_t>("f:popup90_cc", 0).first;
    const std::size_t shells = PMP::connected_components(sm, cc);
    if (shells > 1) {
      std::vector<std::size_t> levels;
      auto volume_of = sm.add_property_map<SM::Face_index, std::size_t>("f:popup90_volume", 0).first;
      PMP::volume_connected_components(sm, volume_of,
                                       CGAL::parameters::face_connected_component_map(cc)
                                           .nesting_levels(std::ref(levels))
                                           .do_orientation_tests(false));
      std::vector<std::size_t> inner;
      for (std::size_t i = 0; i < levels.size(); ++i)
        if (levels[i] > 0) inner.push_back(i);
      if (!inner.empty()) {
        PMP::remove_connected_components(sm, inner, cc);
        sm.collect_garbage();
        inf.repairs.push_back("removed " + std::to_string(inner.size()) + " inner shell" +
                              (inner.size() == 1 ? "" : "s") + " (internal cavities, or solids inside the model)");
      }
      sm.remove_property_map(volume_of);
      PMP::orient_to_bound_a_volume(sm);  // every remaining shell outward
    }
    sm.remove_property_map(cc);
  }
  if (!PMP::is_outward_oriented(sm)) {
    PMP::reverse_face_orientations(sm);
    inf.repairs.push_back("reversed the face orientation (it was inside out)");
  }
  if (!key.empty()) {
    const std::lock_guard<std::mutex> lock(m);
    cache = {key, sm, inf};
  }
  return sm;
}

Mesh read_target(const Design& d, TargetInfo* info) {
  TargetInfo local;
  TargetInfo& inf = info ? *info : local;
  const SM sm = repaired_mesh(d, inf);
  const Target& t = *d.target;
  const std::string where = d.source_path + ": target.file: " + inf.path;
  // Place (SPEC §7): orient (rotate, up), scale, translate.
  const Orientation orient(t, sm);
  Mesh m;
  std::vector<uint32_t> idx(sm.number_of_vertices() + sm.number_of_removed_vertices(), 0);
  for (auto v : sm.vertices()) {
    const auto& q = sm.point(v);
    Vec3 r = orient(q) * t.scale + Vec3(t.translate[0], t.translate[1], t.translate[2]);
    // As written to NAME.target.stl: every engine sees the same target.
    volatile float fx = static_cast<float>(r.x), fy = static_cast<float>(r.y), fz = static_cast<float>(r.z);
    r = Vec3(fx, fy, fz);
    idx[v.idx()] = static_cast<uint32_t>(m.vertices.size());
    m.vertices.push_back(r);
  }
  for (auto f : sm.faces()) {
    std::array<uint32_t, 3> tri{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) tri[k++] = idx[v.idx()];
    m.triangles.push_back(tri);
  }
  const MeshReport r = analyze(m);
  inf.triangles = m.triangles.size();
  inf.bbox = r.bbox;
  inf.volume = r.volume;
  if (!(r.volume > 0)) throw Error(where + ": the mesh encloses no volume");
  return m;
}

Vec3 target_extent(const Design& d) {
  TargetInfo inf;
  const SM sm = read_mesh(d, inf);
  const Orientation orient(*d.target, sm);
  Vec3 lo(1e300), hi(-1e300);
  for (auto v : sm.vertices()) {
    const Vec3 r = orient(sm.point(v));
    lo = glm::min(lo, r), hi = glm::max(hi, r);
  }
  return hi - lo;
}

Mesh load_target(const Design& d, TargetInfo* info) {
  TargetInfo local;
  TargetInfo& inf = info ? *info : local;
  Mesh m = read_target(d, &inf);
  const std::string where = d.source_path + ": target.file: " + inf.path;
  // The pop-up lives in the base box x [0, U], y [−D, 0], z [0, H] (90° frame).
  const Box3& b = inf.bbox;
  if (b.max.x < 0 || b.min.x > d.base.width || b.max.y < -d.base.depth || b.min.y > 0 || b.max.z < 0 ||
      b.min.z > d.base.height)
    throw Error(where + ": placed, the target (x [" + fmt_len(b.min.x) + ", " + fmt_len(b.max.x) + "], y [" +
                fmt_len(b.min.y) + ", " + fmt_len(b.max.y) + "], z [" + fmt_len(b.min.z) + ", " + fmt_len(b.max.z) +
                "]) lies entirely outside the base box (x [0, " + fmt_len(d.base.width) + "], y [-" +
                fmt_len(d.base.depth) + ", 0], z [0, " + fmt_len(d.base.height) +
                "]): check target.scale, target.up and target.translate");
  return m;
}

}  // namespace popup90
