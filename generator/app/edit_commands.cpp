// popup90 init / add / resize / move / delete / list: the design file is read, changed in memory,
// checked against the constraints and only then written back (atomically, in the canonical layout).
#include <cstdio>
#include <filesystem>
#include <functional>

#include "commands.hpp"
#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"
#include "popup90/geom/mesh.hpp"
#include "popup90/model/constraints.hpp"
#include "popup90/model/design_edit.hpp"
#include "popup90/model/design_json.hpp"
#include "popup90/model/target_mesh.hpp"

namespace fs = std::filesystem;

namespace popup90::cli {

namespace {

const auto len = fmt_short;

// Checks the changed design; writes it unless it breaks a constraint (then the file is left as it
// was, unless allow_invalid). `what` is said on success.
int commit(const Design& d, const std::string& path, bool allow_invalid, const std::string& what) {
  const Kinematics k(d);
  const std::vector<Violation> v = check_constraints(d, k);
  for (const auto& line : violation_lines(path, v)) std::fprintf(stderr, "%s\n", line.c_str());
  if (!v.empty() && !allow_invalid) {
    std::fprintf(
        stderr,
        "popup90: refused: the edit would break %zu constraint%s; %s is unchanged (--allow-invalid writes it anyway)\n",
        v.size(), v.size() == 1 ? "" : "s", path.c_str());
    return kViolations;
  }
  const std::string text = design_to_json(d);
  parse_design(text, path);  // what is written must read back
  write_file_atomic(path, text);
  std::fprintf(stderr, "%s: %s%s\n", path.c_str(), what.c_str(),
               v.empty() ? "" : " (constraints violated, written as asked)");
  return 0;
}

// Read, change, check and write under the folder's lock: two edits at once both land, one after
// the other (and each sees the other's result, so they never choose the same new id).
int edit(const EditArgs& a, const std::function<std::string(Design&)>& change) {
  const FolderLock lock(a.design);
  Design d = load_design(a.design);
  const std::string what = change(d);
  return commit(d, a.design, a.allow_invalid, what);
}

// "x 15.3..35.4, width 20.1, height 4, depth 33.3" (x as in the frame, not the offset).
std::string sizes(const Design& d, int id) {
  const Component& c = *d.find(id);
  const Kinematics k(d);
  const ComponentGeometry& g = k.component(id);
  return "x " + len(g.x0) + ".." + len(g.x1) + ", width " + len(c.width) + ", height " + len(c.height) + ", depth " +
         len(c.depth);
}

}  // namespace

Base parse_base(const std::string& text) {
  Base b;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf", &b.width, &b.height, &b.depth) != 3 || !(b.width > 0) ||
      !(b.height > 0) || !(b.depth > 0))
    throw Error("--base " + text + ": expected three lengths > 0, U,H,D in mm");
  return b;
}

int init(const InitArgs& a) {
  const FolderLock lock(a.out);
  refuse_overwriting_input(a.out, a.target, "the target mesh");
  if (file_exists(a.out) && !a.force) throw Error(a.out + ": exists; not overwriting it (use --force)");
  Design d;
  std::string stem = fs::path(a.out).filename().string();
  d.name = a.name.empty() ? stem.substr(0, stem.find('.')) : a.name;
  d.source_path = a.out;
  std::string placed;
  if (!a.target.empty()) {
    // Stored relative to the design file, so the folder can move.
    std::error_code ec;
    const fs::path rel = fs::relative(fs::absolute(a.target), fs::absolute(a.out).parent_path(), ec);
    d.target = Target{ec || rel.empty() ? fs::absolute(a.target).string() : rel.string(), a.scale, a.up[0], {0, 0, 0}};
    TargetInfo info;
    read_target(d, &info);
    fit_base_to_target(d, info.bbox, a.margin, a.behind);
    const Vec3 s = info.bbox.max - info.bbox.min;
    placed = "; target " + len(s.x) + " x " + len(s.y) + " x " + len(s.z) + " mm (" + std::to_string(info.triangles) +
             " triangles), centred in X, " + len(a.behind * 100) + " % of its depth behind the wall, its bottom " +
             len(kSink) + " mm below the floor";
  } else {
    if (a.base.empty()) throw Error("init: give --target MESH (the base is fitted to it) or --base U,H,D");
    const Base b = parse_base(a.base);
    d.base = {quantize(b.width), quantize(b.height), quantize(b.depth)};
  }
  const int rc = commit(d, a.out, a.allow_invalid,
                        "new design \"" + d.name + "\", base " + len(d.base.width) + " x " + len(d.base.height) +
                            " x " + len(d.base.depth) + " mm" + placed);
  if (rc == 0) std::fprintf(stderr, "next: popup90 add %s --on base\n", a.out.c_str());
  return rc;
}

int add(const EditArgs& a) {
  int id = 0;
  const int rc = edit(a, [&](Design& d) {
    const FoldRef f = parse_fold_ref(d, a.on);
    id = add_component(d, f, {a.at, a.width, a.height, a.depth});
    return "added component " + std::to_string(id) + " on " + to_string(f) + ": " + sizes(d, id);
  });
  if (rc == 0) std::printf("%d\n", id);  // for scripts: ID=$(popup90 add ...)
  return rc;
}

int resize(const EditArgs& a) {
  if (!a.width && !a.height && !a.depth) throw Error("resize: give --width, --height or --depth");
  return edit(a, [&](Design& d) {
    resize_component(d, a.id, {a.width, a.height, a.depth});
    return "resized component " + std::to_string(a.id) + ": " + sizes(d, a.id);
  });
}

int move(const EditArgs& a) {
  if (a.dx.has_value() == a.x.has_value())
    throw Error("move: give one of --dx (a shift) or --x (the new offset on the parent fold)");
  return edit(a, [&](Design& d) {
    const Component* c = d.find(a.id);
    if (!c) throw Error("component " + std::to_string(a.id) + " is not in " + a.design);
    move_component(d, a.id, a.dx ? *a.dx : *a.x - c->x);
    return "moved component " + std::to_string(a.id) + " (and what is on it): " + sizes(d, a.id);
  });
}

int remove(const EditArgs& a) {
  return edit(a, [&](Design& d) {
    const std::vector<int> gone = delete_component(d, a.id);
    std::string s = "deleted component " + std::to_string(a.id);
    if (gone.size() > 1) {
      s += " and its descendants";
      for (size_t i = 1; i < gone.size(); ++i) s += (i == 1 ? " " : ", ") + std::to_string(gone[i]);
    }
    return s;
  });
}

int list(const std::string& design) {
  std::fputs(tree_text(load_design(design)).c_str(), stdout);
  return 0;
}

}  // namespace popup90::cli
