// Prints a CSG program as a parametric OpenSCAD file (templates/popup.scad.mustache).
#pragma once
#include <string>

#include "popup90/csg/csg.hpp"

namespace popup90 {

struct ScadOptions {
  bool standalone = false;  // inline scad_lib/popup90.scad instead of `use <popup90.scad>`
  std::string source;       // design file name, for the header
  std::string summary;      // one line about the design
  bool has_target = false;
  double min_length = 0;  // shortest patch / free length: T must not exceed it
};

std::string emit_scad(const csg::Program& prog, const ScadOptions& opt);
// An expression as the generated file writes it: "10.5 - $g", "$g_f / 2", numbers in their
// shortest round-trip form (OpenSCAD computes with exactly the native engine's numbers).
std::string scad_expr(const csg::Expr& e);

// The library, as inlined into a standalone file.
const std::string& scad_library_text();
// OUT/popup90.scad: the library with its content hash, so an edited copy is recognised too.
const std::string& scad_library_file();

// Content hash written in the generated header ("// popup90-hash: ..." at the start of a line),
// so an edited file is recognised: is_unedited(text) iff the file is as popup90 wrote it.
std::string stamp_hash(const std::string& text_with_placeholder);
bool is_unedited(const std::string& text);
bool is_generated_by_popup90(const std::string& text);
// The guard of a generated file's place (OutputSet::Guard): Error for a file popup90 did not
// write or one edited since, unless `force`.
void check_generated_file(const std::string& path, const std::string& text, bool force);
// Text safe inside a `//` comment: control characters (a newline would end the comment and make
// the rest code) and non-ASCII bytes become '?'.
std::string comment_text(const std::string& s);

}  // namespace popup90
