// popup90 init / add / resize / move / delete / list / import-layout: the design file is read, changed
// in memory, checked against the constraints and only then written back (atomically, in the
// canonical layout).
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>

#include "commands.hpp"
#include "options.hpp"
#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"
#include "popup90/geom/mesh.hpp"
#include "popup90/model/constraints.hpp"
#include "popup90/model/design_edit.hpp"
#include "popup90/model/design_json.hpp"
#include "popup90/model/prototype_layout.hpp"
#include "popup90/model/target_mesh.hpp"
#include "popup90/pipeline/auto_design.hpp"
#include "terminal.hpp"

namespace fs = std::filesystem;

namespace popup90::cli {

namespace {

struct InitArgs {
  std::string out, name, base;  // base "U,H,D" for a design without target
  TargetPlacement t;
  bool force = false, allow_invalid = false;
};

struct EditArgs {
  std::string design;
  bool allow_invalid = false;
  // add
  std::string on;
  std::optional<double> at, width, height, depth;
  bool automatic = false;  // add --auto
  int most = 3;            // add --auto: at most this many new components
  // resize / move / delete
  int id = 0;
  std::optional<double> dx, x;
};

struct ImportArgs {
  std::string layout, base, name, out, target, up = "z";
  double scale = 1;
  bool force = false;
};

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

std::string target_file_for(const std::string& mesh, const std::string& design) {
  std::error_code ec;
  const fs::path rel = fs::relative(fs::absolute(mesh), fs::absolute(design).parent_path(), ec);
  return ec || rel.empty() ? fs::absolute(mesh).string() : rel.string();
}

Design design_for_target(const std::string& out, const std::string& name, const TargetPlacement& t,
                         std::string* placed) {
  Design d;
  const std::string stem = fs::path(out).filename().string();
  d.name = name.empty() ? stem.substr(0, stem.find('.')) : name;
  d.source_path = out;
  d.target = Target{target_file_for(t.target, out), t.scale, t.up, {0, 0, 0}, !t.no_repair};
  if (!t.rotate.empty()) d.target->rotate = {t.rotate[0], t.rotate[1], t.rotate[2]};
  if (t.size) {  // scaled so its largest extent (rotated, up) is the size asked
    const Vec3 e = target_extent(d);
    d.target->scale = *t.size / std::max({e.x, e.y, e.z});
  }
  TargetInfo info;
  read_target(d, &info);
  for (const auto& r : info.repairs) std::fprintf(stderr, "%s: repaired: %s\n", t.target.c_str(), r.c_str());
  fit_base_to_target(d, info.bbox, t.margin, t.behind);
  const Vec3 s = info.bbox.max - info.bbox.min;
  if (placed)
    *placed = "; target " + len(s.x) + " x " + len(s.y) + " x " + len(s.z) + " mm (" + std::to_string(info.triangles) +
              " triangles), centred in X, " + len(t.behind * 100) + " % of its depth behind the wall, its bottom " +
              len(kSink) + " mm below the floor";
  return d;
}

int init(const InitArgs& a) {
  const FolderLock lock(a.out);
  refuse_overwriting_input(a.out, a.t.target, "the target mesh");
  if (file_exists(a.out) && !a.force) throw Error(a.out + ": exists; not overwriting it (use --force)");
  Design d;
  std::string placed;
  if (!a.t.target.empty()) {
    d = design_for_target(a.out, a.name, a.t, &placed);
  } else {
    if (a.base.empty()) throw Error("init: give --target MESH (the base is fitted to it) or --base U,H,D");
    const std::string stem = fs::path(a.out).filename().string();
    d.name = a.name.empty() ? stem.substr(0, stem.find('.')) : a.name;
    d.source_path = a.out;
    const Base b = parse_base(a.base);
    d.base = {quantize(b.width), quantize(b.height), quantize(b.depth)};
  }
  const int rc = commit(d, a.out, a.allow_invalid,
                        "new design \"" + d.name + "\", base " + len(d.base.width) + " x " + len(d.base.height) +
                            " x " + len(d.base.depth) + " mm" + placed);
  if (rc == 0) std::fprintf(stderr, "next: popup90 add %s --on base\n", a.out.c_str());
  return rc;
}

// add --auto: the free part of one fold filled by the layout search (a component, or a few with
// what stands on them), confirmed by the pipeline like `popup90 auto`; the rest kept as it is.
int add_auto(const EditArgs& a) {
  if (a.at || a.width || a.height || a.depth)
    throw Error("add --auto chooses the place and the sizes itself: drop --at, --width, --height and --depth");
  const FolderLock lock(a.design);
  const Design d = load_design(a.design);
  if (!d.target) throw Error(a.design + ": add --auto needs a design with a target mesh");
  const FoldRef f = parse_fold_ref(d, a.on);
  layout::Around around;
  around.kept = d.components;
  around.fold = f;
  layout::Options o;
  o.max_components = a.most;
  TerminalProgress progress(false);
  const AutoResult r = auto_design(d, o, nullptr, &progress, around);
  if (r.added_ids.empty()) {
    std::string why;
    for (const auto& x : r.dropped) why += "; dropped " + x;
    throw Error(a.design + ": add --auto: nothing found on " + to_string(f) + " that keeps every check" +
                (why.empty() ? " (the voxel model found no free part worth a component)" : why));
  }
  std::string what = "added";
  for (const int id : r.added_ids) what += " component " + std::to_string(id) + " (" + sizes(r.design, id) + "),";
  what.back() = ';';
  what += " front surface coverage " + fmt_short(100 * r.surface.front_ratio()) + " %";
  const int rc = commit(r.design, a.design, false, what);
  if (rc == 0)
    for (const int id : r.added_ids) std::printf("%d\n", id);
  return rc;
}

int add(const EditArgs& a) {
  if (a.automatic) return add_auto(a);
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

// The prototype's layout file into a design (its base size is not in the file).
int import_layout(const ImportArgs& a) {
  const Base b = parse_base(a.base);
  std::vector<std::string> warnings;
  Design d = import_prototype_layout(a.layout, b, a.scale, &warnings);
  for (const auto& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (!a.target.empty()) d.target = Target{target_file_for(a.target, a.out), a.scale, a.up, {0, 0, 0}};
  if (!a.name.empty()) {
    d.name = a.name;
  } else {
    const std::string stem = fs::path(a.out).filename().string();
    d.name = stem.substr(0, stem.find('.'));
  }
  const std::string text = design_to_json(d);
  parse_design(text, a.out);  // the result must read back as a valid design
  refuse_overwriting_input(a.out, a.layout, "the layout file");
  refuse_overwriting_input(a.out, a.target, "the target mesh");
  if (file_exists(a.out) && !a.force) throw Error(a.out + ": exists; not overwriting it (use --force)");
  write_file_atomic(a.out, text);
  std::printf("wrote %s: %zu components\n", a.out.c_str(), d.components.size());
  return 0;
}

void add_placement_options(CLI::App* sub, TargetPlacement& t) {
  sub->add_option("--up", t.up, "the target's axis that points up: x, -x, y, -y, z or -z (default z)")
      ->check(CLI::IsMember(kUpAxes));
  sub->add_option("--rotate", t.rotate,
                  "rx,ry,rz: degrees about x, then y, then z (about the mesh's centre), before --up")
      ->delimiter(',')
      ->expected(3);
  auto* scale =
      sub->add_option("--scale", t.scale, "length factor from the mesh's unit to mm (default 1)")->check(positive());
  sub->add_option("--size", t.size, "scale the target so its largest extent is this many mm")
      ->check(positive())
      ->excludes(scale);
  sub->add_option("--margin", t.margin, "room around the target, mm (default 5)")->check(non_negative());
  sub->add_option("--behind", t.behind,
                  "share of the target's depth behind the wall, lost to the pop-up (default 0.4; "
                  "the folds must cut into the target for its shape to be kept)")
      ->check(between(0, 0.95));
  sub->add_flag("--no-repair", t.no_repair,
                "refuse an open or self-intersecting mesh instead of repairing it (stored in the design)");
}

void add_edit_commands(CLI::App& app, Command& chosen) {
  // The design loop (paper §4): init, add, resize, move, delete, list; and the prototype's layouts.
  const auto ia = std::make_shared<InitArgs>();
  auto* ini = app.add_subcommand("init", "start a design: a base fitted to the target (or --base), no components yet");
  ini->add_option("-o,--output", ia->out, "the new *.popup.json")->required();
  ini->add_option("--target", ia->t.target, "target mesh (STL, OFF, OBJ, PLY, 3MF); the base fits its bounding box");
  add_placement_options(ini, ia->t);
  ini->add_option("--base", ia->base, "without a target: base size U,H,D in mm");
  ini->add_option("--name", ia->name, "design name (default: from the output file)");
  ini->add_flag("--force", ia->force, "overwrite an existing design file");
  ini->add_flag("--allow-invalid", ia->allow_invalid,
                "write it even when the base breaks a constraint (e.g. larger than the bed)");
  on_run(ini, chosen, [ia] { return init(*ia); });

  const auto ea = std::make_shared<EditArgs>();
  auto edit_cmd = [&](const char* cmd, const char* help, bool with_id) {
    auto* sub = app.add_subcommand(cmd, help);
    sub->add_option("design", ea->design, "the *.popup.json design (rewritten in place)")->required();
    if (with_id) sub->add_option("id", ea->id, "component id (popup90 list shows them)")->required()->check(positive());
    sub->add_flag("--allow-invalid", ea->allow_invalid, "write the edit even when it breaks a constraint");
    return sub;
  };
  auto sizes = [&](CLI::App* sub, const char* width, const char* height, const char* depth) {
    sub->add_option("--width", ea->width, width)->check(positive());
    sub->add_option("--height", ea->height, height)->check(positive());
    sub->add_option("--depth", ea->depth, depth)->check(positive());
  };
  auto* add_cmd =
      edit_cmd("add", "add a component on a concave fold, centred on its free part; prints the new id", false);
  add_cmd
      ->add_option("--on", ea->on,
                   "the fold: base, ID.vertical (the foot of V(ID)) or ID.horizontal (the back of H(ID))")
      ->required();
  add_cmd
      ->add_option("--at", ea->at,
                   "centre it at this X, on a free part of the fold (default: the middle of its longest free part; "
                   "popup90 list shows them)")
      ->check(finite());
  add_cmd->add_flag("--auto", ea->automatic,
                    "fill the fold's free part with what the layout search finds best (a component or a few, "
                    "with what stands on them), verified like popup90 auto; prints the new ids");
  add_cmd->add_option("--most", ea->most, "with --auto: at most this many new components (default 3)")
      ->check(CLI::Range(1, 50));
  sizes(add_cmd, "width u (default 0.8 of the free part)",
        "height a of its vertical patch (default 0.35 of the free wall)",
        "depth b of its horizontal patch (default 0.35 of the free floor)");
  on_run(add_cmd, chosen, [ea] { return add(*ea); });
  auto* rsz =
      edit_cmd("resize", "change a component's sizes (width about its centre; what is on it stays in place)", true);
  sizes(rsz, "new width u", "new height a", "new depth b");
  on_run(rsz, chosen, [ea] { return resize(*ea); });
  auto* mov = edit_cmd("move", "move a component and everything on it along its fold", true);
  mov->add_option("--dx", ea->dx, "shift along X, mm")->check(finite());
  mov->add_option("--x", ea->x, "new offset from the parent fold's left end, mm")->check(finite());
  on_run(mov, chosen, [ea] { return move(*ea); });
  auto* del = edit_cmd("delete", "delete a component and all its descendants", true);
  on_run(del, chosen, [ea] { return remove(*ea); });
  auto* lst = app.add_subcommand("list", "print the component tree: sizes, fold positions, free parts of every fold");
  lst->add_option("design", ea->design, "the *.popup.json design")->required();
  on_run(lst, chosen, [ea] { return list(ea->design); });

  const auto im = std::make_shared<ImportArgs>();
  auto* imp = app.add_subcommand("import-layout", "convert the prototype's layout file into a design");
  imp->add_option("layout", im->layout, "the prototype's LAYOUT.txt")->required();
  imp->add_option("--base", im->base, "base size U,H,D in mm (not stored in the layout file)")->required();
  imp->add_option("--scale", im->scale, "length factor from the layout's unit to mm (the prototype uses cm: 10)")
      ->required()
      ->check(positive());
  imp->add_option("--name", im->name, "design name (default: from the output file)");
  imp->add_option("-o,--output", im->out, "output *.popup.json")->required();
  imp->add_flag("--force", im->force, "overwrite an existing design file");
  imp->add_option("--target", im->target, "target mesh of the layout (scaled by --scale like the layout)");
  imp->add_option("--up", im->up, "up axis of the target: z or y (the prototype's meshes are y up)")
      ->check(CLI::IsMember({"z", "y"}));
  on_run(imp, chosen, [im] { return import_layout(*im); });
}

}  // namespace popup90::cli
