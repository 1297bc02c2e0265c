// 3MF core specification, the parts popup90 needs: the model part named by the package's root
// relationship (3D/3dmodel.model by convention), its <resources> objects (a <mesh>, or <components>
// referring to other objects with a transform) and its <build> items (object + transform).
#include "popup90/geom/mesh_3mf.hpp"

#include <tinyxml2.h>
#include <zip.h>

#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include "popup90/base/error.hpp"

namespace popup90 {

namespace {

// The local name of an element ("m:vertex" -> "vertex"): producers may prefix the core namespace.
std::string local(const tinyxml2::XMLElement* e) {
  const std::string n = e->Name();
  const auto c = n.find(':');
  return c == std::string::npos ? n : n.substr(c + 1);
}

std::string entry_text(zip_t* z, const std::string& name, const std::string& where) {
  zip_stat_t st;
  if (zip_stat(z, name.c_str(), 0, &st) != 0) return {};
  if (st.size > (size_t{1} << 30)) throw Error(where + ": " + name + " is larger than 1 GiB");
  zip_file_t* f = zip_fopen(z, name.c_str(), 0);
  if (!f) throw Error(where + ": cannot read " + name + " in the package");
  std::string text(st.size, '\0');
  const zip_int64_t n = zip_fread(f, text.data(), st.size);
  zip_fclose(f);
  if (n != static_cast<zip_int64_t>(st.size)) throw Error(where + ": " + name + " is truncated");
  return text;
}

// 3MF transforms: "m00 m01 m02 m10 m11 m12 m20 m21 m22 m30 m31 m32", points as row vectors:
// p' = (x, y, z, 1) · M.
using Transform = std::array<double, 12>;
constexpr Transform kIdentity{1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};

Transform parse_transform(const char* text, const std::string& where) {
  if (!text) return kIdentity;
  std::istringstream in(text);
  Transform t{};
  for (double& v : t)
    if (!(in >> v) || !std::isfinite(v)) throw Error(where + ": a transform is not 12 finite numbers: " + text);
  return t;
}
Transform then(const Transform& a, const Transform& b) {  // a, then b
  Transform r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) {
      double v = i == 3 ? b[9 + j] : 0;
      for (int k = 0; k < 3; ++k) v += a[3 * i + k] * b[3 * k + j];
      r[3 * i + j] = v;
    }
  return r;
}
Vec3 apply(const Transform& t, const Vec3& p) {
  return {p.x * t[0] + p.y * t[3] + p.z * t[6] + t[9], p.x * t[1] + p.y * t[4] + p.z * t[7] + t[10],
          p.x * t[2] + p.y * t[5] + p.z * t[8] + t[11]};
}

double unit_in_mm(const char* unit, const std::string& where) {
  const std::string u = unit ? unit : "millimeter";
  static const std::map<std::string, double> units{{"micron", 0.001}, {"millimeter", 1}, {"centimeter", 10},
                                                   {"inch", 25.4},    {"foot", 304.8},   {"meter", 1000}};
  const auto it = units.find(u);
  if (it == units.end()) throw Error(where + ": unknown unit \"" + u + "\"");
  return it->second;
}

struct Reader {
  std::string where;
  std::map<std::string, const tinyxml2::XMLElement*> objects;  // id -> <object>
  Mesh out;
  int depth = 0;

  void add(const std::string& id, const Transform& t) {
    const auto it = objects.find(id);
    if (it == objects.end())
      throw Error(where + ": a build item or component names object " + id + ", which is not there");
    if (++depth > 16) throw Error(where + ": components nest deeper than 16 (a cycle?)");
    for (const auto* e = it->second->FirstChildElement(); e; e = e->NextSiblingElement()) {
      if (local(e) == "mesh") add_mesh(e, t);
      if (local(e) == "components")
        for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
          if (local(c) == "component") {
            const char* oid = c->Attribute("objectid");
            if (!oid) throw Error(where + ": a component without objectid");
            add(oid, then(parse_transform(c->Attribute("transform"), where), t));
          }
    }
    --depth;
  }

  void add_mesh(const tinyxml2::XMLElement* mesh, const Transform& t) {
    const uint32_t base = static_cast<uint32_t>(out.vertices.size());
    size_t n = 0;
    for (const auto* part = mesh->FirstChildElement(); part; part = part->NextSiblingElement()) {
      if (local(part) == "vertices") {
        for (const auto* v = part->FirstChildElement(); v; v = v->NextSiblingElement()) {
          if (local(v) != "vertex") continue;
          double x = 0, y = 0, z = 0;
          if (v->QueryDoubleAttribute("x", &x) || v->QueryDoubleAttribute("y", &y) ||
              v->QueryDoubleAttribute("z", &z) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
            throw Error(where + ": a vertex without three finite coordinates");
          out.vertices.push_back(apply(t, {x, y, z}));
          n++;
        }
      } else if (local(part) == "triangles") {
        for (const auto* tr = part->FirstChildElement(); tr; tr = tr->NextSiblingElement()) {
          if (local(tr) != "triangle") continue;
          int64_t v[3];
          if (tr->QueryInt64Attribute("v1", &v[0]) || tr->QueryInt64Attribute("v2", &v[1]) ||
              tr->QueryInt64Attribute("v3", &v[2]))
            throw Error(where + ": a triangle without its three vertex indices");
          for (int64_t i : v)
            if (i < 0 || static_cast<size_t>(i) >= n)
              throw Error(where + ": a triangle names vertex " + std::to_string(i) + " of a mesh of " +
                          std::to_string(n));
          out.triangles.push_back({base + static_cast<uint32_t>(v[0]), base + static_cast<uint32_t>(v[1]),
                                   base + static_cast<uint32_t>(v[2])});
        }
      }
    }
  }
};

}  // namespace

Mesh read_3mf(const std::string& path) {
  const std::string where = path;
  int err = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_RDONLY, &err);
  if (!z) throw Error(where + ": not a 3MF package (not a zip archive)");
  std::string model_name = "3D/3dmodel.model", model;
  try {
    // The model part the package's root relationship names (3D/3dmodel.model by convention).
    tinyxml2::XMLDocument rels;
    const std::string r = entry_text(z, "_rels/.rels", where);
    if (!r.empty() && rels.Parse(r.data(), r.size()) == tinyxml2::XML_SUCCESS && rels.RootElement())
      for (const auto* e = rels.RootElement()->FirstChildElement(); e; e = e->NextSiblingElement()) {
        const char* type = e->Attribute("Type");
        const char* target = e->Attribute("Target");
        if (type && target && std::strstr(type, "/3dmodel")) {
          model_name = target[0] == '/' ? target + 1 : target;
          break;
        }
      }
    model = entry_text(z, model_name, where);
  } catch (...) {
    zip_close(z);
    throw;
  }
  zip_close(z);
  if (model.empty()) throw Error(where + ": the package has no model part (" + model_name + ")");
  tinyxml2::XMLDocument doc;
  if (doc.Parse(model.data(), model.size()) != tinyxml2::XML_SUCCESS || !doc.RootElement() ||
      local(doc.RootElement()) != "model")
    throw Error(where + ": " + model_name + " is not a 3MF model (" +
                (doc.ErrorID() ? std::string(doc.ErrorStr()) : "no <model> element") + ")");
  const tinyxml2::XMLElement* root = doc.RootElement();
  const double mm = unit_in_mm(root->Attribute("unit"), where);
  Reader rd{where + ": " + model_name, {}, {}, 0};
  const tinyxml2::XMLElement* build = nullptr;
  for (const auto* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    if (local(e) == "resources")
      for (const auto* o = e->FirstChildElement(); o; o = o->NextSiblingElement())
        if (local(o) == "object" && o->Attribute("id")) rd.objects[o->Attribute("id")] = o;
    if (local(e) == "build") build = e;
  }
  if (!build) throw Error(rd.where + ": no <build> element");
  const Transform unit{mm, 0, 0, 0, mm, 0, 0, 0, mm, 0, 0, 0};
  for (const auto* item = build->FirstChildElement(); item; item = item->NextSiblingElement()) {
    if (local(item) != "item") continue;
    const char* oid = item->Attribute("objectid");
    if (!oid) throw Error(rd.where + ": a build item without objectid");
    rd.add(oid, then(parse_transform(item->Attribute("transform"), rd.where), unit));
  }
  if (rd.out.triangles.empty()) throw Error(rd.where + ": the build holds no triangles");
  return rd.out;
}

}  // namespace popup90
