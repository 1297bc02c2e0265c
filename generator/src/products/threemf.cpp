#include "popup90/products/threemf.hpp"

#include <cstdio>
#include <filesystem>
#include <string>

#include <zip.h>

#include "popup90/base/cleanup.hpp"
#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"

namespace popup90 {

namespace {

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string model_xml(const Mesh& m, const std::string& title) {
  std::string o;
  o.reserve(64 * (m.vertices.size() + m.triangles.size()) + 1024);
  o += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<model unit=\"millimeter\" xml:lang=\"en-US\" "
       "xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\">\n"
       " <metadata name=\"Title\">" +
       xml_escape(title) +
       "</metadata>\n"
       " <metadata name=\"Application\">popup90</metadata>\n"
       " <resources>\n  <object id=\"1\" type=\"model\" name=\"" +
       xml_escape(title) + "\">\n   <mesh>\n    <vertices>\n";
  char b[160];
  // Float precision, as the STL beside it stores them.
  for (const auto& v : m.vertices) {
    std::snprintf(b, sizeof b, "     <vertex x=\"%.9g\" y=\"%.9g\" z=\"%.9g\"/>\n", static_cast<float>(v.x),
                  static_cast<float>(v.y), static_cast<float>(v.z));
    o += b;
  }
  o += "    </vertices>\n    <triangles>\n";
  for (const auto& t : m.triangles) {
    std::snprintf(b, sizeof b, "     <triangle v1=\"%u\" v2=\"%u\" v3=\"%u\"/>\n", t[0], t[1], t[2]);
    o += b;
  }
  o += "    </triangles>\n   </mesh>\n  </object>\n </resources>\n <build>\n  <item objectid=\"1\"/>\n "
       "</build>\n</model>\n";
  return o;
}

const char* kContentTypes =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<Types xmlns=\"http://schemas.openxmlformats.org/package/2006/content-types\">"
    "<Default Extension=\"rels\" ContentType=\"application/vnd.openxmlformats-package.relationships+xml\"/>"
    "<Default Extension=\"model\" ContentType=\"application/vnd.ms-package.3dmanufacturing-3dmodel+xml\"/></Types>\n";
const char* kRels =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<Relationships xmlns=\"http://schemas.openxmlformats.org/package/2006/relationships\">"
    "<Relationship Target=\"/3D/3dmodel.model\" Id=\"rel0\" "
    "Type=\"http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel\"/></Relationships>\n";

}  // namespace

void write_3mf(const std::string& path, const Mesh& m, const std::string& title) {
  const TrackedPath tmp_file(temp_name_in(folder_of(path)));
  const std::string& tmp = tmp_file.path();
  const std::string model = model_xml(m, title);
  int err = 0;
  zip_t* z = zip_open(tmp.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  if (!z) throw Error(path + ": cannot create the 3MF archive (libzip error " + std::to_string(err) + ")");
  auto add = [&](const char* name, const std::string& text) {
    zip_source_t* src = zip_source_buffer(z, text.data(), text.size(), 0);  // text outlives zip_close
    const zip_int64_t at = src ? zip_file_add(z, name, src, ZIP_FL_ENC_UTF_8 | ZIP_FL_OVERWRITE) : -1;
    // Deflate at level 1: a tenth of the time of the default level, for a few percent in size.
    // A fixed time (1980-01-01, the first a zip can hold): the same mesh gives the same bytes.
    if (at < 0 || zip_set_file_compression(z, static_cast<zip_uint64_t>(at), ZIP_CM_DEFLATE, 1) < 0 ||
        zip_file_set_mtime(z, static_cast<zip_uint64_t>(at), 315532800, 0) < 0) {
      if (src && at < 0) zip_source_free(src);
      const std::string why = zip_strerror(z);
      zip_discard(z);
      std::filesystem::remove(tmp);
      throw Error(path + ": cannot write " + name + " into the 3MF archive: " + why);
    }
  };
  const std::string types = kContentTypes, rels = kRels;
  add("[Content_Types].xml", types);
  add("_rels/.rels", rels);
  add("3D/3dmodel.model", model);
  if (zip_close(z) != 0) {
    const std::string why = zip_strerror(z);
    zip_discard(z);
    std::filesystem::remove(tmp);
    throw Error(path + ": cannot write the 3MF archive: " + why);
  }
  replace_with(tmp, path);
}

}  // namespace popup90
