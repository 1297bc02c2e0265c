#include "popup90/pipeline/auto_design.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <optional>

#include "popup90/base/error.hpp"
#include "popup90/base/parallel.hpp"
#include "popup90/model/constraints.hpp"
#include "popup90/model/design_edit.hpp"
#include "popup90/model/target_mesh.hpp"
#include "popup90/pipeline/pipeline.hpp"
#include "popup90/verify/printability.hpp"

namespace popup90 {

namespace {

// A confirmed layout covering this much of the front is not worth confirming another orientation
// for (the next could add at most 1 - kEnough).
constexpr double kEnough = 0.98;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The planned components still in the tree, as the design's components (ids kept).
std::vector<Component> components_of(const std::vector<layout::Planned>& tree) {
  std::vector<Component> out;
  for (const auto& p : tree) out.push_back(p.c);
  return out;
}

bool is_leaf(const std::vector<layout::Planned>& tree, int id) {
  return std::none_of(tree.begin(), tree.end(), [&](const layout::Planned& p) { return p.c.parent == id; });
}

int parent_of(const std::vector<layout::Planned>& tree, int id) {
  for (const auto& p : tree)
    if (p.c.id == id) return p.c.parent;
  return 0;
}

// Removes component `id` and its descendants; returns how many.
size_t drop_subtree(std::vector<layout::Planned>& tree, int id) {
  std::vector<int> gone{id};
  for (size_t i = 0; i < gone.size(); ++i)
    for (const auto& p : tree)
      if (p.c.parent == gone[i]) gone.push_back(p.c.id);
  const size_t before = tree.size();
  std::erase_if(tree, [&](const layout::Planned& p) { return std::count(gone.begin(), gone.end(), p.c.id) > 0; });
  return before - tree.size();
}

bool is_kept(const std::vector<layout::Planned>& tree, int id) {
  return std::any_of(tree.begin(), tree.end(), [&](const layout::Planned& p) { return p.c.id == id && p.kept; });
}

// The new leaf that adds least, preferring those `named` (ids a failure names), else any new
// leaf (0: none; kept components are never dropped).
int weakest_leaf(const std::vector<layout::Planned>& tree, const std::vector<int>& named) {
  int best = 0;
  double gain = 1e300;
  for (int pass = 0; pass < 2 && best == 0; ++pass)
    for (const auto& p : tree) {
      if (!is_leaf(tree, p.c.id) || p.kept) continue;
      if (pass == 0 && std::find(named.begin(), named.end(), p.c.id) == named.end()) continue;
      if (p.gain < gain) gain = p.gain, best = p.c.id;
    }
  return best;
}

// Component ids in a patch name ("the vertical patch of component 3", "V3", ...): every number
// that is an id of the tree.
std::vector<int> ids_in(const std::string& text, const std::vector<layout::Planned>& tree) {
  std::vector<int> out;
  for (size_t i = 0; i < text.size();) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
    const int id = std::stoi(text.substr(i, j - i));
    if (std::any_of(tree.begin(), tree.end(), [&](const layout::Planned& p) { return p.c.id == id; }))
      out.push_back(id);
    i = j;
  }
  return out;
}

// The orientations whose layouts cover most, best first (the first of equals first), each with
// its design (the base fitted to it): the target read once (repaired, scaled) and placed each way
// as load_target would, all scored on a coarse model, the best four again at the search's own.
struct Ranked {
  Orientation q;
  Design d;
  layout::Proposal proposal;  // at the search's own resolution, with its bound
};
std::vector<Ranked> ranked_orientations(const Design& d, const layout::Options& o, const AutoPlacement& a,
                                        Progress& pr) {
  Design raw = d;
  raw.target->up = "z", raw.target->rotate = {0, 0, 0}, raw.target->translate = {0, 0, 0};
  const Mesh m0 = read_target(raw);
  const Box3 b0 = vertex_bounds(m0);
  const Vec3 centre = (b0.min + b0.max) * 0.5;
  layout::Options ranking = o;
  ranking.bound = false;  // only the chosen one's
  layout::Options coarse = ranking;
  coarse.samples = std::min<size_t>(o.samples, 10000);
  coarse.corners = std::min(o.corners, 1000.0);
  const Vec3 e = b0.max - b0.min;
  // Half the search's resolution (auto_layout.hpp: the base's largest side / 150, at least 0.5 mm).
  coarse.voxel = std::max(1.0, std::max({e.x, e.y, e.z}) / 75);
  const std::vector<Orientation> all = orientations();
  struct Way {
    Design d;
    Mesh placed;
  };
  auto place = [&](const Orientation& q) {
    Way w{d, m0};
    w.d.target->up = q.up, w.d.target->rotate = q.rotate;
    const glm::dmat3 turn = target_rotation(*w.d.target);
    for (auto& v : w.placed.vertices) v = up_to_z(q.up, turn * (v - centre) + centre);
    fit_base_to_target(w.d, vertex_bounds(w.placed), a.margin, a.behind);
    const Vec3 shift(w.d.target->translate[0], w.d.target->translate[1], w.d.target->translate[2]);
    for (auto& v : w.placed.vertices) v += shift;
    return w;
  };
  // Coarse first; the best few again at the search's own resolution (a coarse model's hinges
  // meet the target more easily).
  // On both cores: the proposals share nothing but the read mesh.
  std::vector<std::pair<double, size_t>> coarse_front(all.size());
  parallel_for(
      all.size(),
      [&](size_t n) {
        const Way w = place(all[n]);
        coarse_front[n] = {-layout::propose(w.d, w.placed, coarse).front, n};
      },
      [&](size_t done) { pr.status("choosing the orientation (voxel model)", done, all.size() + 4); });
  std::stable_sort(coarse_front.begin(), coarse_front.end());
  std::vector<Ranked> fine(std::min<size_t>(4, coarse_front.size()));
  parallel_for(
      fine.size(),
      [&](size_t k) {
        const size_t n = coarse_front[k].second;
        const Way w = place(all[n]);
        fine[k] = {all[n], w.d, layout::propose(w.d, w.placed, o)};
      },
      [&](size_t done) { pr.status("choosing the orientation (finer)", all.size() + done, all.size() + 4); });
  std::stable_sort(fine.begin(), fine.end(),
                   [](const Ranked& a, const Ranked& b) { return a.proposal.front > b.proposal.front; });
  return fine;
}

}  // namespace

std::string Orientation::str() const {
  const double turn = rotate[0] + rotate[1] + rotate[2];
  return "up " + up + (turn != 0 ? ", turned " + fmt_len(turn) + " degrees about it" : "");
}

std::vector<Orientation> orientations() {
  std::vector<Orientation> out;
  for (const char* up : {"z", "y", "x", "-z", "-y", "-x"})
    for (const double f : {0.0, 90.0, 180.0, 270.0}) {
      Orientation q{up, {0, 0, 0}};
      q.rotate[std::string(up).back() - 'x'] = f;
      out.push_back(q);
    }
  return out;
}

namespace {

// The layout of one placement: proposed, then confirmed (see auto_design.hpp).
// `proposal`: the search's, when the ranking of orientations made it already.
AutoResult lay_out(Design d, const layout::Options& o, const layout::Around& around, Progress& pr,
                   const layout::Proposal* proposal = nullptr) {
  AutoResult r;
  const auto t0 = std::chrono::steady_clock::now();
  TargetCache targets;
  d.components.clear();
  pr.status("reading the target");
  const Prepared empty = prepare(d, nullptr, Upto::checks, &targets);
  pr.status("searching a layout (voxel model)");
  r.proposal = proposal ? *proposal : layout::propose(d, *empty.target, o, around);
  r.search_seconds = seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  std::vector<layout::Planned> tree = r.proposal.components;
  double cap = o.ratio_cap;
  const Box3 base{{0, -d.base.depth, 0}, {d.base.width, 0, d.base.height}};
  r.target_height = height_in_base(empty.target_info.bbox, d.base);
  if (!around.kept.empty() && r.target_height > 0) {
    // The kept components' print may be taller than the cap already: new ones are not to blame.
    d.components = around.kept;
    pr.status("measuring the kept components' print");
    const Prepared k = prepare(d, nullptr, Upto::program, &targets);
    const Box3 b = analyze(as_stored(k.engine->print(k.program))).bbox;
    cap = std::max(cap, (b.max.z - b.min.z) / r.target_height);
  }
  int asked_again = 0;  // searches under a lower cap
  double search_cap = o.ratio_cap;
  for (;;) {
    d.components = components_of(tree);
    const Kinematics k(d);
    const std::vector<Violation> v = check_constraints(d, k);
    if (!v.empty()) {
      // The first one a new component breaks (a kept one's: the new one beside it that adds least).
      const auto fresh = std::find_if(
          v.begin(), v.end(), [&](const Violation& x) { return x.component != 0 && !is_kept(tree, x.component); });
      const Violation& x = fresh != v.end() ? *fresh : v.front();
      const int id = fresh != v.end() ? x.component : weakest_leaf(tree, {});
      if (id == 0) throw Error(d.source_path + ": automatic layout: " + x.str());
      const size_t n = drop_subtree(tree, id);
      r.dropped.push_back("component " + std::to_string(id) + (n > 1 ? " and what stands on it" : "") + ": " + x.str());
      continue;
    }
    r.confirmations++;
    pr.status("confirming " + std::to_string(tree.size()) + " components (build, fold check, print)",
              size_t(r.confirmations), 0);
    // A build the engine refuses (a boolean it cannot make manifold) is a problem of this tree,
    // like the others: the leaf that adds least goes.
    std::optional<Prepared> prepared;
    Printability pa;
    FoldCheck fc;
    double height = 0;
    std::string failed;
    try {
      prepared.emplace(prepare(d, nullptr, Upto::program, &targets));
      const Mesh print = as_stored(prepared->engine->print(prepared->program));
      pa = check_printability(prepared->kin, prepared->design.print, print);
      fc = fold_check(*prepared);
      const MeshReport mr = analyze(print);
      height = mr.bbox.max.z - mr.bbox.min.z;
    } catch (const Error& e) {
      failed = e.what();
    }
    std::string problem;
    std::vector<int> named;
    bool too_tall = false;
    if (!failed.empty()) {
      problem = "the build fails: " + failed;
    } else if (!fc.ok()) {
      const FoldContact& c = fc.interferences.front();
      problem = "fold check: " + c.a + " meets " + c.b;
      named = ids_in(c.a + " " + c.b, tree);
    } else if (!pa.ok()) {
      problem = "printability: " + pa.problems.front();
      named = ids_in(pa.problems.front(), tree);
    } else if (const auto fb = std::find_if(prepared->notes.patches.begin(), prepared->notes.patches.end(),
                                            [&](const auto& kv) {
                                              return kv.second.shape == PatchNotes::Shape::fallback &&
                                                     is_leaf(tree, kv.first.component) &&
                                                     !is_kept(tree, kv.first.component) &&
                                                     parent_of(tree, kv.first.component) != 0;
                                            });
               fb != prepared->notes.patches.end()) {
      // A leaf standing on another that the target would not trim keeps its rectangle, sticking
      // out of the model: not worth its place (a root's or a parent's is kept, and said).
      problem = std::string(to_string(fb->first.kind)) + " patch keeps its rectangle: " + fb->second.why;
      named = {fb->first.component};
    } else if (r.target_height > 0 && height / r.target_height > cap + 1e-9) {
      too_tall = true;
      problem = "the print would be " + fmt_len(height) + " mm tall (ratio " + fmt_len(height / r.target_height) +
                " > " + fmt_len(cap) + ")";
      // The deepest relief first.
      double deepest = -1;
      int id = 0;
      for (const auto& q : tree)
        if (is_leaf(tree, q.c.id) && !q.kept && q.relief > deepest) deepest = q.relief, id = q.c.id;
      if (id) named = {id};
    }
    if (!problem.empty() && too_tall && asked_again < 2 && r.target_height > 0) {
      // The voxels' rounding: the search again under a cap lowered by the excess.
      layout::Options lower = o;
      lower.ratio_cap = std::max(0.01, search_cap - (height / r.target_height - cap) - 0.005);
      search_cap = lower.ratio_cap;
      lower.bound = false;
      ++asked_again;
      pr.status("searching again under a lower cap (the print was " + fmt_len(height) + " mm tall)");
      const double bound = r.proposal.bound;
      r.proposal = layout::propose(d, *empty.target, lower, around);
      r.proposal.bound = bound;
      tree = r.proposal.components;
      r.dropped.push_back("the layout of the cap " + fmt_len(o.ratio_cap) + ": " + problem + "; searched again under " +
                          fmt_len(lower.ratio_cap));
      continue;
    }
    if (problem.empty()) {
      r.design = d;
      r.added_ids.clear();
      for (const auto& q : tree)
        if (!q.kept) r.added_ids.push_back(q.c.id);
      pr.status("measuring the surface coverage");
      const Prepared& p = *prepared;
      const std::vector<Mesh> bodies = posed_bodies(p, 90);
      std::vector<const Mesh*> parts;
      for (const auto& m : bodies) parts.push_back(&m);
      r.surface = surface_coverage(*p.target, parts, base, 1.0, o.samples, o.seed);
      r.print_height = height;
      r.fallbacks = p.notes.stats.fallbacks;
      r.closest = fc.closest;
      if (!around.kept.empty()) break;  // kept components keep their ids; new ones follow them
      // Ids 1, 2, ... in tree order (parents first), as `add` would have numbered them.
      std::vector<std::pair<int, int>> ids;
      for (size_t i = 0; i < r.design.components.size(); ++i) ids.emplace_back(r.design.components[i].id, int(i) + 1);
      auto renumber = [&](int id) {
        for (auto [from, to] : ids)
          if (from == id) return to;
        return 0;
      };
      for (auto& c : r.design.components) c.id = renumber(c.id), c.parent = renumber(c.parent);
      for (int& id : r.added_ids) id = renumber(id);
      break;
    }
    const int id = weakest_leaf(tree, named);
    if (id == 0)
      throw Error(d.source_path + ": automatic layout: even " +
                  (tree.empty() ? std::string("the bare base") : "the kept components alone") + " fail: " + problem);
    drop_subtree(tree, id);
    r.dropped.push_back("component " + std::to_string(id) + ": " + problem);
  }
  r.confirm_seconds = seconds_since(t1);
  return r;
}

}  // namespace

AutoResult auto_design(Design d, const layout::Options& o, const AutoPlacement* choose, Progress* progress,
                       const layout::Around& around) {
  Progress& pr = or_silent(progress);
  if (!d.target) throw Error(d.source_path + ": automatic layout needs a target mesh");
  if (!choose || !around.kept.empty() || around.fold) {
    AutoResult r = lay_out(d, o, around, pr);
    pr.finish();
    return r;
  }
  // The ranking's best few confirmed by the pipeline (its voxel model only estimates what the
  // builder keeps); the one that covers most wins (fewer components at equal coverage, then the
  // ranking's order).
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Ranked> ranked = ranked_orientations(d, o, *choose, pr);
  const double ranking = seconds_since(t0);
  const size_t most = std::min(ranked.size(), size_t(o.seconds > 0 ? std::max(4, o.confirm) : std::max(1, o.confirm)));
  // One after the other: the exact kernel's handles are not safe to use on two threads at once
  // (a crash in CGAL::Handle::decref when tried).
  AutoResult best;
  bool have = false;
  std::string tried;
  const auto t1 = std::chrono::steady_clock::now();
  int runs = 0;
  std::exception_ptr first_error;
  // Past `most` only while nothing confirmed has a component (every one dropped, or the builds
  // failed): the next orientations of the ranking, up to the four it scored finely.
  for (size_t k = 0; k < ranked.size(); ++k) {
    if (k >= most && have && !best.design.components.empty()) break;
    if (k > 0 && o.seconds > 0 && seconds_since(t0) > o.seconds) break;
    if (k > 0 && best.surface.front_ratio() >= kEnough && !best.design.components.empty()) break;
    AutoResult r;
    try {
      r = lay_out(ranked[k].d, o, around, pr, &ranked[k].proposal);
    } catch (const Error&) {
      if (!first_error) first_error = std::current_exception();
      tried += (k ? ", " : "") + ranked[k].q.str() + " failed";
      continue;
    }
    r.orientation = ranked[k].q.str();
    runs += r.confirmations;
    const auto better = [&](const AutoResult& a, const AutoResult& b) {
      const double fa = a.surface.front_ratio(), fb = b.surface.front_ratio();
      if (std::abs(fa - fb) > 0.002) return fa > fb;
      return a.design.components.size() < b.design.components.size();
    };
    tried += (k ? ", " : "") + ranked[k].q.str() + " " + fmt_len(100 * r.surface.front_ratio()) + " %";
    if (!have || better(r, best)) best = std::move(r), have = true;
  }
  if (!have && first_error) std::rethrow_exception(first_error);
  best.confirm_seconds = seconds_since(t1);
  best.confirmations = runs;
  best.search_seconds = ranking;
  best.orientations_confirmed = tried;
  pr.finish();
  return best;
}

}  // namespace popup90
