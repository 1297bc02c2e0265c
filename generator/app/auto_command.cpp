// popup90 auto: a complete design for a mesh (base, components, print parameters), laid out by
// the voxel search and confirmed by the pipeline (pipeline/auto_design.hpp).
#include <cstdio>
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
  bool force = false, quiet = false;
  bool choose = false;  // neither --up nor --rotate: auto chooses the orientation
};

int run_auto(const AutoArgs& a) {
  const FolderLock lock(a.out);
  refuse_overwriting_input(a.out, a.t.target, "the target mesh");
  if (file_exists(a.out) && !a.force) throw Error(a.out + ": exists; not overwriting it (use --force)");
  Design d = design_for_target(a.out, a.name, a.t);
  if (!a.profile.empty()) {
    std::map<std::string, double> values;
    apply_named_profile(a.profile, values);
    set_print_values(d.print, values);
  }
  TerminalProgress progress(a.quiet);
  const AutoPlacement placement{a.t.margin, a.t.behind};
  const AutoResult r = auto_design(d, a.o, a.choose ? &placement : nullptr, &progress);
  if (!r.orientation.empty()) std::fprintf(stderr, "orientation: %s (the best of 24)\n", r.orientation.c_str());
  const std::string text = design_to_json(r.design);
  parse_design(text, a.out);  // what is written must read back
  write_file_atomic(a.out, text);
  const auto pct = [](double v) { return fmt_short(100 * v) + " %"; };
  std::fprintf(stderr, "%s: %zu components; front surface coverage %s, print %s mm tall (ratio %s, cap %s)\n",
               a.out.c_str(), r.design.components.size(), pct(r.surface.front_ratio()).c_str(),
               fmt_short(r.print_height).c_str(), fmt_short(r.ratio()).c_str(), fmt_short(a.o.ratio_cap).c_str());
  std::fprintf(
      stderr, "  search %.2f s (voxel %s mm, predicted front coverage %s), confirmation %.2f s (%d pipeline run%s)%s\n",
      r.search_seconds, fmt_short(r.proposal.voxel).c_str(), pct(r.proposal.front).c_str(), r.confirm_seconds,
      r.confirmations, r.confirmations == 1 ? "" : "s",
      r.fallbacks ? (", " + std::to_string(r.fallbacks) + " patches kept their rectangle").c_str() : "");
  for (const auto& x : r.dropped) std::fprintf(stderr, "  dropped %s\n", terminal_text(x).c_str());
  std::fprintf(stderr, "next: popup90 render %s -o out/%s.stl\n", a.out.c_str(), r.design.name.c_str());
  return 0;
}

}  // namespace

void add_auto_command(CLI::App& app, Command& chosen) {
  const auto a = std::make_shared<AutoArgs>();
  auto* sub = app.add_subcommand(
      "auto", "lay out a pop-up for a mesh automatically: base, components and print parameters, checked and verified");
  sub->add_option("mesh", a->t.target, "target mesh (STL, OFF, OBJ, PLY, 3MF)")->required();
  sub->add_option("-o,--output", a->out, "the new *.popup.json")->required();
  add_placement_options(sub, a->t);
  sub->add_option("--components", a->o.max_components, "at most this many components (default 12)")
      ->check(CLI::Range(1, 200));
  sub->add_option("--ratio", a->o.ratio_cap,
                  "the tallest flat print allowed, as a share of the target's height (Table 1; default 0.35)")
      ->check(between(0.05, 1));
  sub->add_option("--seed", a->o.seed, "seed of the surface samples (default 1): the same seed, the same design");
  sub->add_option("--voxel", a->o.voxel, "voxel size of the search, mm (default: the base's largest side / 150)")
      ->check(non_negative());
  sub->add_option("--profile", a->profile, "print parameters of a saved profile (popup90 profile list)");
  sub->add_option("--name", a->name, "design name (default: from the output file)");
  sub->add_flag("--force", a->force, "overwrite an existing design file");
  sub->add_flag("-q,--quiet", a->quiet, "no progress on the terminal");
  on_run(sub, chosen, [a, sub] {
    a->choose = sub->count("--up") == 0 && sub->count("--rotate") == 0;
    return run_auto(*a);
  });
}

}  // namespace popup90::cli
