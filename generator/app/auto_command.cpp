// popup90 auto: a complete design for a mesh (base, components, print parameters), laid out by
// the voxel search and confirmed by the pipeline (pipeline/auto_design.hpp).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "options.hpp"
#include "popup90/base/error.hpp"
#include "popup90/base/files.hpp"
#include "popup90/model/design_json.hpp"
#include "popup90/model/profiles.hpp"
#include "popup90/pipeline/auto_design.hpp"
#include "terminal.hpp"

namespace popup90::cli {

namespace {

struct AutoArgs {
  std::string out, name, profile;
  TargetPlacement t;
  layout::Options o;
  std::vector<int> keep;
  bool force = false, quiet = false;
  bool choose = false;     // neither --up nor --rotate: auto chooses the orientation
  bool placement = false;  // a placement option was given
};

bool is_design_file(const std::string& path) {
  return path.size() > 5 && path.compare(path.size() - 5, 5, ".json") == 0;
}

// An existing design laid out again around the components kept (and their ancestors): its
// base, target placement and print parameters stay.
Design relayout_input(const AutoArgs& a, const std::string& out, layout::Around& around) {
  if (a.placement)
    throw Error(a.t.target +
                ": a design keeps its target's placement; --up, --rotate, --size, --scale, --margin, "
                "--behind and --no-repair are for a mesh");
  Design d = load_design(a.t.target);
  if (!d.target) throw Error(a.t.target + ": automatic layout needs a design with a target mesh");
  std::vector<int> keep;
  for (const int id : a.keep) {
    if (!d.find(id)) throw Error(a.t.target + ": --keep " + std::to_string(id) + ": no such component");
    for (const Component* c = d.find(id); c; c = c->parent ? d.find(c->parent) : nullptr)
      if (std::find(keep.begin(), keep.end(), c->id) == keep.end()) {
        if (c->id != id) std::fprintf(stderr, "keeping %d too: %d stands on it\n", c->id, id);
        keep.push_back(c->id);
      }
  }
  if (out == a.t.target && a.keep.empty() && !a.force && !d.components.empty())
    throw Error(a.t.target + ": would replace its " + std::to_string(d.components.size()) +
                " components; name the ones to keep with --keep IDS, write elsewhere with -o, or --force");
  for (const Component& c : d.components)  // parents first, as loaded
    if (std::find(keep.begin(), keep.end(), c.id) != keep.end()) around.kept.push_back(c);
  // The target stays where it is: a relative path, from the new design's folder.
  namespace fs = std::filesystem;
  if (!fs::path(d.target->file).is_absolute())
    d.target->file = target_file_for((fs::path(a.t.target).parent_path() / d.target->file).string(), out);
  d.source_path = out;
  if (!a.name.empty()) d.name = a.name;
  return d;
}

int run_auto(const AutoArgs& a) {
  const bool relayout = is_design_file(a.t.target);
  if (!relayout && a.out.empty()) throw Error("auto: give -o D.popup.json for the new design");
  if (!relayout && !a.keep.empty()) throw Error("auto: --keep needs a design (D.popup.json) to keep components of");
  const std::string out = a.out.empty() ? a.t.target : a.out;
  const FolderLock lock(out);
  if (!relayout) refuse_overwriting_input(out, a.t.target, "the target mesh");
  if (file_exists(out) && !a.force && out != a.t.target)
    throw Error(out + ": exists; not overwriting it (use --force)");
  layout::Around around;
  Design d = relayout ? relayout_input(a, out, around) : design_for_target(out, a.name, a.t);
  if (!a.profile.empty()) {
    std::map<std::string, double> values;
    apply_named_profile(a.profile, values);
    set_print_values(d.print, values);
  }
  TerminalProgress progress(a.quiet);
  const AutoPlacement placement{a.t.margin, a.t.behind};
  const AutoResult r = auto_design(d, a.o, a.choose && !relayout ? &placement : nullptr, &progress, around);
  if (!r.orientation.empty())
    std::fprintf(stderr, "orientation: %s (of 24 ranked on the voxel model, confirmed: %s)\n", r.orientation.c_str(),
                 r.orientations_confirmed.c_str());
  const std::string text = design_to_json(r.design);
  parse_design(text, out);  // what is written must read back
  write_file_atomic(out, text);
  const auto pct = [](double v) { return fmt_short(100 * v) + " %"; };
  const size_t added = r.added_ids.size(), kept = relayout ? r.design.components.size() - added : 0;
  if (relayout)
    std::fprintf(stderr, "kept %zu component%s, added %zu\n", kept, kept == 1 ? " as it was" : "s as they were", added);
  std::fprintf(stderr, "%s: %zu components; front surface coverage %s, print %s mm tall (ratio %s, cap %s)\n",
               out.c_str(), r.design.components.size(), pct(r.surface.front_ratio()).c_str(),
               fmt_short(r.print_height).c_str(), fmt_short(r.ratio()).c_str(), fmt_short(a.o.ratio_cap).c_str());
  if (r.proposal.bound >= 0)
    std::fprintf(stderr, "  no tree can cover more than %s of the front at this cap (the per-slab staircase bound)\n",
                 pct(r.proposal.bound).c_str());
  std::fprintf(
      stderr,
      "  search %.2f s (voxel %s mm, predicted front coverage %s%s), confirmation %.2f s (%d pipeline run%s)%s\n",
      r.search_seconds, fmt_short(r.proposal.voxel).c_str(), pct(r.proposal.front).c_str(),
      kept ? " by the new components" : "", r.confirm_seconds, r.confirmations, r.confirmations == 1 ? "" : "s",
      r.fallbacks ? (", " + std::to_string(r.fallbacks) + " patches kept their rectangle").c_str() : "");
  for (const auto& x : r.dropped) std::fprintf(stderr, "  dropped %s\n", terminal_text(x).c_str());
  std::fprintf(stderr, "next: popup90 render %s -o out/%s.stl\n", out.c_str(), r.design.name.c_str());
  return 0;
}

}  // namespace

void add_auto_command(CLI::App& app, Command& chosen) {
  const auto a = std::make_shared<AutoArgs>();
  auto* sub = app.add_subcommand(
      "auto", "lay out a pop-up for a mesh automatically: base, components and print parameters, checked and verified");
  sub->add_option("mesh", a->t.target,
                  "target mesh (STL, OFF, OBJ, PLY, 3MF), or a *.popup.json design to lay out again (its placement "
                  "and print parameters kept)")
      ->required();
  sub->add_option("-o,--output", a->out, "the new *.popup.json (default for a design: the design itself)");
  sub->add_option("--keep", a->keep,
                  "IDS: with a design, keep these components (and what they stand on) as they are, and lay out "
                  "the rest around them")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  add_placement_options(sub, a->t);
  sub->add_option("--components", a->o.max_components, "at most this many components (default 12)")
      ->check(CLI::Range(1, 200));
  sub->add_option("--ratio", a->o.ratio_cap,
                  "the tallest flat print allowed, as a share of the target's height (Table 1; default 0.35)")
      ->check(between(0.05, 1));
  sub->add_option("--confirm", a->o.confirm,
                  "choosing the orientation: confirm the best this many with the real pipeline, keep the one that "
                  "covers most (default 2; at most the 4 the voxel model scored finely)")
      ->check(CLI::Range(1, 4));
  sub->add_option("--seconds", a->o.seconds,
                  "time budget: confirm more orientations (up to 4) while it lasts; the result then depends on the "
                  "machine's speed (default: none, --confirm decides)")
      ->check(non_negative());
  sub->add_option("--seed", a->o.seed, "seed of the surface samples (default 1): the same seed, the same design");
  sub->add_option("--voxel", a->o.voxel, "voxel size of the search, mm (default: the base's largest side / 150)")
      ->check(non_negative());
  sub->add_option("--profile", a->profile, "print parameters of a saved profile (popup90 profile list)");
  sub->add_option("--name", a->name, "design name (default: from the output file)");
  sub->add_flag("--force", a->force,
                "overwrite an existing design file (for a design laid out again in place: without --keep)");
  sub->add_flag("-q,--quiet", a->quiet, "no progress on the terminal");
  on_run(sub, chosen, [a, sub] {
    a->choose = sub->count("--up") == 0 && sub->count("--rotate") == 0;
    for (const char* o : {"--up", "--rotate", "--size", "--scale", "--margin", "--behind", "--no-repair"})
      a->placement = a->placement || sub->count(o) > 0;
    return run_auto(*a);
  });
}

}  // namespace popup90::cli
