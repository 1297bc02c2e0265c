// CGAL translation unit #1 (inexact kernel): mesh files in (STL and OFF by popup90's own readers),
// checks, safe repairs.
#include "popup90/model/target_mesh.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"

namespace popup90 {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SM = CGAL::Surface_mesh<K::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace fs = std::filesystem;
}  // namespace

namespace {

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

std::string target_path(const Design& d) {
  if (!d.target) throw Error("internal: target_path on a design without target");
  fs::path p(d.target->file);
  // Beside the design file itself: a design opened through a symbolic link finds its own target.
  if (p.is_relative()) p = fs::path(resolve_links(d.source_path)).parent_path() / p;
  return p.lexically_normal().string();
}

Mesh read_target(const Design& d, TargetInfo* info) {
  const std::string path = target_path(d);
  const Target& t = *d.target;
  const fs::path p(path);
  const std::string where = d.source_path + ": target.file: " + path;
  std::error_code ec;
  if (const std::string why = file_problem(path); !why.empty()) throw Error(where + ": " + why);
  const std::string ext = p.extension().string();
  if (ext != ".stl" && ext != ".STL" && ext != ".off" && ext != ".OFF" && ext != ".obj" && ext != ".OBJ" &&
      ext != ".ply" && ext != ".PLY")
    throw Error(where + ": unsupported format " + quote_text(ext) + " (STL, OFF, OBJ or PLY)");
  if (fs::file_size(p, ec) == 0) throw Error(where + ": the file is empty");

  TargetInfo local;
  TargetInfo& inf = info ? *info : local;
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
  }
  // Counted as read: STL and OFF before a mesh is built of them, OBJ and PLY after.
  auto limit = [&](size_t n) {
    if (n > kMaxTargetTriangles)
      throw Error(where + ": the mesh has " + std::to_string(n) + " faces, more than popup90's limit of " +
                  std::to_string(kMaxTargetTriangles) +
                  " (about 1 GiB of memory for the exact booleans): simplify it first, "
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
  if (!CGAL::is_triangle_mesh(sm)) {
    PMP::triangulate_faces(sm);
    inf.repairs.push_back("triangulated polygonal faces");
  }
  if (!CGAL::is_closed(sm)) {
    PMP::stitch_borders(sm);
    if (CGAL::is_closed(sm)) inf.repairs.push_back("stitched duplicated border edges");
  }
  size_t boundary = 0;
  for (auto h : sm.halfedges())
    if (sm.is_border(h)) boundary++;
  if (boundary > 0)
    throw Error(where + ": the mesh is not closed: " + std::to_string(boundary) +
                " boundary edges (holes must be filled before it can bound a volume)");
  std::vector<std::pair<SM::Face_index, SM::Face_index>> pairs;
  PMP::self_intersections(sm.faces(), sm, std::back_inserter(pairs));
  if (!pairs.empty())
    throw Error(where + ": the mesh intersects itself: " + std::to_string(pairs.size()) +
                " pairs of faces cross (repair it, e.g. with a mesh-repair tool, before using it as a target)");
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

  // Place: scale, up axis (y up: (x, y, z) -> (x, -z, y), as the prototype's frame), translate.
  Mesh m;
  std::vector<uint32_t> idx(sm.number_of_vertices() + sm.number_of_removed_vertices(), 0);
  for (auto v : sm.vertices()) {
    const auto& q = sm.point(v);
    Vec3 r(q.x() * t.scale, q.y() * t.scale, q.z() * t.scale);
    if (t.up == 'y') r = Vec3(r.x, -r.z, r.y);
    r += Vec3(t.translate[0], t.translate[1], t.translate[2]);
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
