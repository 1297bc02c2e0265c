// CGAL translation unit #1 (inexact kernel): mesh files in, checks, safe repairs.
#include "popup90/target_mesh.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include "popup90/error.hpp"

namespace popup90 {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SM = CGAL::Surface_mesh<K::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace fs = std::filesystem;
}  // namespace

namespace {
// Plain OFF is checked before CGAL reads it: face lines must hold integer vertex indices in
// range (CGAL's scanner converts a negative index to size_t: undefined behaviour, found by
// fuzzing, tests/bad/off_negative_index.off). Returns the declared face count.
size_t check_off(const std::string& path, const std::string& where) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    if (auto h = l.find('#'); h != std::string::npos) l.erase(h);
    if (l.find_first_not_of(" \t\r") != std::string::npos) lines.push_back(l);
  }
  if (lines.empty()) return 0;
  std::istringstream head(lines[0]);
  std::string word;
  head >> word;
  // Every header CGAL reads as text OFF (COFF, NOFF, "OFF" with junk after it, ...) has the same
  // face lines; binary OFF and the dimension-prefixed nOFF / 4OFF are left to CGAL.
  if (word.find("OFF") == std::string::npos || lines[0].find("BINARY") != std::string::npos || word[0] == 'n' || word[0] == '4')
    return 0;
  size_t at = 1;
  long long nv = -1, nf = -1;
  if (!(head >> nv >> nf)) {
    if (lines.size() < 2) throw Error(where + ": OFF file without vertex and face counts");
    std::istringstream counts(lines[at++]);
    if (!(counts >> nv >> nf)) throw Error(where + ": OFF file without vertex and face counts");
  }
  if (nv < 0 || nf < 0) throw Error(where + ": OFF counts must not be negative (" + std::to_string(nv) + " vertices, " + std::to_string(nf) + " faces)");
  if (lines.size() < at + static_cast<size_t>(nv) + static_cast<size_t>(nf))
    throw Error(where + ": OFF file declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces but has " +
                std::to_string(lines.size() - at) + " lines of them: truncated");
  for (long long f = 0; f < nf; ++f) {
    std::istringstream fl(lines[at + nv + f]);
    long long k = 0;
    if (!(fl >> k) || k < 3) throw Error(where + ": OFF face " + std::to_string(f) + " does not start with a vertex count >= 3");
    for (long long i = 0; i < k; ++i) {
      std::string tok;
      long long idx = -1;
      size_t used = 0;
      if (!(fl >> tok)) throw Error(where + ": OFF face " + std::to_string(f) + " has fewer than " + std::to_string(k) + " indices");
      try {
        idx = std::stoll(tok, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != tok.size() || idx < 0 || idx >= nv)
        throw Error(where + ": OFF face " + std::to_string(f) + " has vertex index " + tok + " (the file has " + std::to_string(nv) + " vertices)");
    }
  }
  return static_cast<size_t>(nf);
}
}  // namespace

Mesh load_target(const Design& d, TargetInfo* info) {
  if (!d.target) throw Error("internal: load_target on a design without target");
  const Target& t = *d.target;
  fs::path p(t.file);
  if (p.is_relative()) p = fs::path(d.source_path).parent_path() / p;
  const std::string path = p.lexically_normal().string();
  const std::string where = d.source_path + ": target.file: " + path;
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw Error(where + ": is a folder, not a mesh file");
  if (!fs::is_regular_file(p, ec)) throw Error(where + ": no such file");
  const std::string ext = p.extension().string();
  if (ext != ".stl" && ext != ".STL" && ext != ".off" && ext != ".OFF" && ext != ".obj" && ext != ".OBJ" &&
      ext != ".ply" && ext != ".PLY")
    throw Error(where + ": unsupported format \"" + ext + "\" (STL, OFF, OBJ or PLY)");
  if (fs::file_size(p, ec) == 0) throw Error(where + ": the file is empty");

  TargetInfo local;
  TargetInfo& inf = info ? *info : local;
  inf = TargetInfo{};
  inf.path = path;
  // STL goes through popup90's own reader first: it says what is wrong with a broken file
  // (truncated, a count that disagrees with the size, non-finite coordinates).
  size_t faces = 0;  // as the file declares them, before CGAL builds a mesh of them
  if (ext == ".stl" || ext == ".STL") {
    try {
      faces = read_stl(path).triangles.size();
    } catch (const Error& e) {
      throw Error(d.source_path + ": target.file: " + e.what());
    }
  } else if (ext == ".off" || ext == ".OFF") {
    faces = check_off(path, where);
  }
  if (faces > kMaxTargetTriangles)
    throw Error(where + ": the mesh has " + std::to_string(faces) + " faces, more than popup90's limit of " +
                std::to_string(kMaxTargetTriangles) + " (about 1 GiB of memory for the exact booleans): simplify it first, "
                "e.g. with a mesh decimation tool (a pop-up keeps only what its patches reach)");
  SM sm;
  // read_polygon_mesh repairs and orients polygon soups where it can (duplicate vertices, ...).
  bool ok = false;
  try {
    // The plain reader first (fast); the repairing one for soups it cannot make a mesh of.
    ok = CGAL::IO::read_polygon_mesh(path, sm, CGAL::parameters::verbose(false)) && sm.number_of_faces() > 0 &&
         sm.is_valid(false);
    if (!ok) {
      sm.clear();
      ok = PMP::IO::read_polygon_mesh(path, sm, CGAL::parameters::verbose(false));
    }
  } catch (const std::exception& e) {
    throw Error(where + ": cannot read the mesh: " + e.what());
  }
  if (!ok) throw Error(where + ": cannot read the mesh (malformed file or not a polygon mesh)");
  if (sm.number_of_faces() == 0) throw Error(where + ": the mesh has no faces");
  if (sm.number_of_faces() > kMaxTargetTriangles)
    throw Error(where + ": the mesh has " + std::to_string(sm.number_of_faces()) + " faces, more than popup90's limit of " +
                std::to_string(kMaxTargetTriangles) + ": simplify it first, e.g. with a mesh decimation tool");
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
  // The pop-up lives in the base box x [0, U], y [−D, 0], z [0, H] (90° frame).
  const Box3& b = r.bbox;
  if (b.max.x < 0 || b.min.x > d.base.width || b.max.y < -d.base.depth || b.min.y > 0 || b.max.z < 0 || b.min.z > d.base.height)
    throw Error(where + ": placed, the target (x [" + fmt_len(b.min.x) + ", " + fmt_len(b.max.x) + "], y [" + fmt_len(b.min.y) +
                ", " + fmt_len(b.max.y) + "], z [" + fmt_len(b.min.z) + ", " + fmt_len(b.max.z) +
                "]) lies entirely outside the base box (x [0, " + fmt_len(d.base.width) + "], y [-" + fmt_len(d.base.depth) +
                ", 0], z [0, " + fmt_len(d.base.height) + "]): check target.scale, target.up and target.translate");
  return m;
}

}  // namespace popup90
