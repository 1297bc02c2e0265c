// The segmentation DP of automatic layout (auto_layout.hpp) on the voxel model (voxel_model.hpp).
#include "popup90/layout/auto_layout.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <tuple>

#include "voxel_model.hpp"

namespace popup90::layout {

namespace {

// A concave fold to place components on: its columns, floor row, wall depth, and how high and
// deep its components may reach; what a component there takes from the parent, per column.
struct Socket {
  int i0 = 0, i1 = 0;  // columns [i0, i1)
  int jf = 0, kw = 0;  // floor row, wall depth
  int jmax = 0, kmax = 0;
  int parent = 0;                // component id (0: the base)
  std::vector<float> loss;       // per column from i0 (H-children: the parent's H relief there)
  int loss_lo = 0;               // the columns `loss` covers: [loss_lo, loss_lo + size)
  std::vector<uint8_t> must;     // per column from i0: a component must stand there (empty: none)
  std::vector<uint8_t> blocked;  // per column from i0: none may stand there (a kept one, its gaps)
  int levels = 1;                // this socket's components, and as many levels on them
  // A parent's V fold: its components stand in front of its V plane (depth parent_kV), under its
  // H; their V relief replaces the parent's in their rows, their H relief is the parent's block.
  bool front = false;
  int parent_kV = 0;
  // The fold its components straddle.
  FoldKind kind() const { return parent == 0 ? FoldKind::base : front ? FoldKind::vertical : FoldKind::horizontal; }
  double corners = 3000;  // about as many candidate corners (fewer: every few cells)
};

struct Limits {
  int amin, bmin;  // cells: a patch at least T (and a margin) long
  int wmin, gap, margin;
  int contact;  // cells a hinge must meet the target along
  int slab;     // cells a slab (T) is thick
  int deepest;  // cells: the deepest relief the height cap allows
};

struct Pick {
  int s, e, jH, kV;
  double value;  // with that of `kids`
  int relief;    // cells
  // The components on its H fold it needs (its H relief is deeper than the cap allows where they
  // stand): found with it, kept with it.
  std::shared_ptr<const std::vector<Pick>> kids;
  int kept = 0;  // a kept component's id (0: a new one)
};

// The socket of the components standing on a component's H fold: above its H plane, in front of
// the same wall, behind its V plane; they take its H relief over their columns.
Socket h_socket(const Model& m, const Limits& L, const Socket& parent, const Pick& pk) {
  Socket ch;
  ch.i0 = pk.s + L.margin, ch.i1 = pk.e - L.margin;
  ch.jf = pk.jH, ch.kw = parent.kw, ch.jmax = parent.jmax, ch.kmax = pk.kV - L.bmin;
  ch.loss_lo = pk.s;
  for (int i = pk.s; i < pk.e; ++i) ch.loss.push_back(m.h_gain(i, pk.jH, parent.kw, pk.kV));
  ch.levels = parent.levels - 1;
  return ch;
}

// The components of one socket: disjoint segments with one corner each (the DP of notes §4.4).
class SocketSearch {
 public:
  SocketSearch(const Model& m, const Socket& sk, const Limits& L) : m_(m), sk_(sk), L_(L) {
    n_ = sk.i1 - sk.i0;
    // Candidate corners: every cell, or every few on a fine grid (a few thousand corners).
    const int jlo = sk.jf + L.amin, klo = sk.kw + L.bmin;
    const int spanJ = sk.jmax - jlo + 1, spanK = sk.kmax - klo + 1;
    if (spanJ <= 0 || spanK <= 0 || n_ < L.wmin) return;
    const int step = std::max(1, int(std::ceil(std::sqrt(double(spanJ) * spanK / sk.corners))));
    for (int j = jlo; j <= sk.jmax; j += step) js_.push_back(j);
    for (int k = klo; k <= sk.kmax; k += step) ks_.push_back(k);
    nJ_ = int(js_.size()), nK_ = int(ks_.size());
    const size_t nc = size_t(nJ_) * nK_;
    // Per column: each corner's value, whether its convex fold is inside the target, whether its
    // hinges at the wall (per height) and at the floor (per depth) are; the front-most cell over
    // rows [jf, jH) and the top over depths [kw, kV).
    gain_.resize(size_t(n_) * nc), convex_.resize(size_t(n_) * nc);
    wall_.resize(size_t(n_) * nJ_), foot_.resize(size_t(n_) * nK_);
    mf_.resize(size_t(n_) * nJ_), mt_.resize(size_t(n_) * nK_);
    for (int c = 0; c < n_; ++c) {
      const int i = sk.i0 + c;
      int f = -1, j = sk.jf;  // js_ and ks_ ascend: running maxima
      for (int a = 0; a < nJ_; ++a) {
        wall_[size_t(c) * nJ_ + a] = m.inside(i, js_[a] - 1, sk.kw, 1);
        for (; j < js_[a]; ++j) f = std::max(f, m.front[size_t(i) * m.nj + j]);
        mf_[size_t(c) * nJ_ + a] = f;
      }
      int t = -1, k = sk.kw;
      for (int b = 0; b < nK_; ++b) {
        foot_[size_t(c) * nK_ + b] = m.inside(i, sk.jf, ks_[b] - 1, 2);
        for (; k < ks_[b]; ++k) t = std::max(t, m.top[size_t(i) * m.nk + k]);
        mt_[size_t(c) * nK_ + b] = sk.front ? -1 : t;
      }
      for (int a = 0; a < nJ_; ++a)
        for (int b = 0; b < nK_; ++b) {
          const size_t q = size_t(c) * nc + size_t(a) * nK_ + b;
          gain_[q] = sk.front ? m.v_gain(i, ks_[b], sk.jf, js_[a]) - m.v_gain(i, sk.parent_kV, sk.jf, js_[a])
                              : m.v_gain(i, ks_[b], sk.jf, js_[a]) + m.h_gain(i, js_[a], sk.kw, ks_[b]);
          convex_[q] = m.inside(i, js_[a] - 1, ks_[b] - 1, 4);
        }
    }
  }
  bool empty() const { return nJ_ == 0 || nK_ == 0 || n_ < L_.wmin; }

  // The best disjoint segments, each at its best corner whose patches the target trims into one
  // piece. The DP runs on upper bounds (the best corner by contacts and depth alone); a segment
  // it picks is then measured (connectivity of its patches' layers) and the DP runs again, until
  // every segment it picks was measured.
  // `ok` (if given) says whether the socket's `must` columns could all be given a component.
  std::vector<Pick> run(double lambda, bool* ok = nullptr) {
    lambda_ = lambda;
    if (ok) *ok = true;
    must_count_ = prefix_counts(sk_.must);
    blocked_count_ = prefix_counts(sk_.blocked);
    if (empty()) {
      if (ok) *ok = must_count_.back() == 0;
      return {};
    }
    seg_.assign(size_t(n_ + 1) * (n_ + 1), Seg{});
    for (int s = 0; s + L_.wmin <= n_; ++s)
      scan(s, n_, nullptr, [&](int e, const Cand& c) { at(s, e) = {c.value, c.jH, c.kV, c.relief, false, nullptr}; });
    for (;;) {
      bool feasible = true;
      const std::vector<Pick> picks = dp(lambda, &feasible);
      if (!feasible) {
        if (ok) *ok = false;
        return {};
      }
      bool changed = false;
      for (const Pick& p : picks) {
        Seg& g = at(p.s - sk_.i0, p.e - sk_.i0);
        if (g.measured) continue;
        g = measure(p.s - sk_.i0, p.e - sk_.i0);
        changed = true;
      }
      if (!changed) return picks;
      // Past the budget only measured segments count (a few more rounds pick among them).
      if (measures_ > kMeasures) only_measured_ = true;
    }
  }

 private:
  struct Seg {
    double value = -1e300;
    int jH = 0, kV = 0, relief = 0;
    bool measured = false;
    std::shared_ptr<const std::vector<Pick>> kids;
  };
  // Whether the H relief may be deeper than the cap where components on the H fold will stand.
  bool nests() const { return sk_.levels > 1; }
  struct Cand {
    double value;
    int jH, kV, relief;
    int b;             // kV's index in ks_
    bool held = true;  // its hinges meet the target (else its patches keep their rectangles)
  };
  Seg& at(int s, int e) { return seg_[size_t(s) * (n_ + 1) + e]; }
  // count[c]: the columns before c marked in `mask` (per column from i0; shorter: unmarked).
  std::vector<int> prefix_counts(const std::vector<uint8_t>& mask) const {
    std::vector<int> count(n_ + 1, 0);
    for (int c = 0; c < n_; ++c) count[c + 1] = count[c] + (c < int(mask.size()) && mask[c]);
    return count;
  }

  double loss_of(int a, int b) const {  // the parent's loss over columns [a, b)
    double l = 0;
    for (int i = std::max(a, sk_.loss_lo); i < std::min<int>(b, sk_.loss_lo + int(sk_.loss.size())); ++i)
      l += sk_.loss[i - sk_.loss_lo];
    return l;
  }

  // Segments [s, e) for e up to e_end: the corners whose reliefs are no deeper than allowed and
  // whose hinges meet the target along at least `contact` cells (on the base fold, also those that
  // miss it: `held` false), with their values: the best one to `best`, and all of those of
  // [s, e_end) into `all` (when given).
  template <class F>
  void scan(int s, int e_end, std::vector<Cand>* all, F&& best) {
    const size_t nc = size_t(nJ_) * nK_;
    std::vector<float> acc(nc, 0.0f);
    std::vector<int> foot(nK_, 0), wall(nJ_, 0), convex(nc, 0), MF(nJ_, -1), MT(nK_, -1);
    for (int e = s + 1; e <= e_end; ++e) {
      const int c = e - 1;
      for (int a = 0; a < nJ_; ++a)
        MF[a] = std::max(MF[a], mf_[size_t(c) * nJ_ + a]), wall[a] += wall_[size_t(c) * nJ_ + a];
      for (int b = 0; b < nK_; ++b)
        MT[b] = std::max(MT[b], mt_[size_t(c) * nK_ + b]), foot[b] += foot_[size_t(c) * nK_ + b];
      const float* g = &gain_[size_t(c) * nc];
      const uint8_t* cv = &convex_[size_t(c) * nc];
      for (size_t q = 0; q < nc; ++q) acc[q] += g[q], convex[q] += cv[q];
      if (e - s < L_.wmin) continue;
      const double loss = loss_of(sk_.i0 + s - L_.gap / 2, sk_.i0 + e + L_.gap / 2);
      Cand top{-1e300, 0, 0, 0, 0};
      for (int a = 0; a < nJ_; ++a) {
        const bool wall_held = wall[a] >= L_.contact;
        const int jH = js_[a];
        for (int b = 0; b < nK_; ++b) {
          const size_t q = size_t(a) * nK_ + b;
          const bool held = wall_held && foot[b] >= L_.contact && convex[q] >= L_.contact;
          if (!held && !loose_) continue;
          const int kV = ks_[b];
          const int dv = std::max(0, MF[a] + 1 - kV), dh = std::max(0, MT[b] + 1 - jH);
          if (dv > L_.deepest || (dh > L_.deepest && !nests())) continue;
          // Components on its H fold stay clear of its ends: there its H relief must keep the cap.
          if (dh > L_.deepest && (end_over(s, b, jH) || end_over(e - 1, b, jH))) continue;
          const Cand cd{acc[q] - loss, jH, kV, std::max(dv, std::min(dh, L_.deepest)), b, held};
          if (all && e == e_end) all->push_back(cd);
          if (cd.value > top.value) top = cd;
        }
      }
      if (top.value > -1e299) best(e, top);
    }
  }

  // Whether the cells of a layer (rows or depths along `u` from u0 to u1, over columns [i0, i1);
  // full where any of the T-thick layers is) form one piece, 4-connected.
  template <class Full>
  static bool one_piece(int i0, int i1, int u0, int u1, Full full) {
    const int w = i1 - i0, hgt = u1 - u0;
    if (w <= 0 || hgt <= 0) return false;
    std::vector<uint8_t> cell(size_t(w) * hgt), seen(cell.size(), 0);
    size_t total = 0, start = cell.size();
    for (int x = 0; x < w; ++x)
      for (int y = 0; y < hgt; ++y) {
        cell[size_t(x) * hgt + y] = full(i0 + x, u0 + y);
        if (cell[size_t(x) * hgt + y]) ++total, start = std::min(start, size_t(x) * hgt + y);
      }
    if (total == 0) return false;
    std::vector<size_t> stack{start};
    seen[start] = 1;
    size_t reached = 0;
    while (!stack.empty()) {
      const size_t q = stack.back();
      stack.pop_back();
      ++reached;
      const int x = int(q / hgt), y = int(q % hgt);
      const int nb[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
      for (const auto& p : nb) {
        if (p[0] < 0 || p[0] >= w || p[1] < 0 || p[1] >= hgt) continue;
        const size_t r = size_t(p[0]) * hgt + p[1];
        if (cell[r] && !seen[r]) seen[r] = 1, stack.push_back(r);
      }
    }
    return reached == total;
  }

  bool trims_whole(int s, int e, int jH, int kV) const {
    const int t = L_.slab;  // the slab's layers
    const int i0 = sk_.i0 + s, i1 = sk_.i0 + e;
    auto v_full = [&](int i, int j) {
      for (int k = std::max(sk_.kw, kV - t); k < kV; ++k)
        if (m_.at(i, j, k)) return true;
      return false;
    };
    auto h_full = [&](int i, int k) {
      for (int j = std::max(sk_.jf, jH - t); j < jH; ++j)
        if (m_.at(i, j, k)) return true;
      return false;
    };
    return one_piece(i0, i1, sk_.jf, jH, v_full) && one_piece(i0, i1, sk_.kw, kV, h_full);
  }

  // The segment's best corner whose patches trim whole (the best few tried). Where its H relief
  // would be deeper than the cap, components on its H fold must stand (found here: the corner
  // counts only with them).
  Seg measure(int s, int e) {
    Seg out;
    out.measured = true;
    std::vector<Cand> at_e;
    scan(s, e, &at_e, [](int, const Cand&) {});
    std::sort(at_e.begin(), at_e.end(), [](const Cand& a, const Cand& b) {
      return a.value != b.value ? a.value > b.value : std::tie(a.jH, a.kV) < std::tie(b.jH, b.kV);
    });
    // Segments measured with components on their H folds cost a search each: a few per socket.
    int nested_tries = ++measures_ > 40 ? kNestedTries : 0;
    int tried = 0;                    // corners whose layers were measured
    const Cand* untrimmed = nullptr;  // the best within the cap whose patch would keep its rectangle
    for (size_t k = 0; k < at_e.size() && tried < 48; ++k) {
      const Cand& cd = at_e[k];
      const int b = cd.b;
      std::vector<uint8_t> over(size_t(e - s), 0);
      bool any = false;
      int relief = cd.relief;
      for (int c = s; c < e; ++c) {
        const int dh = std::max(0, mt_[size_t(c) * nK_ + b] + 1 - cd.jH);
        if (dh > L_.deepest)
          over[c - s] = 1, any = true;
        else
          relief = std::max(relief, dh);
      }
      // Too deep an H relief with no search left for what would stand on it: the next corner.
      if (any && (!nests() || nested_tries >= kNestedTries)) continue;
      ++tried;
      if (!cd.held || !trims_whole(s, e, cd.jH, cd.kV)) {
        if (!any && !untrimmed) untrimmed = &cd;
        continue;
      }
      if (!any) {
        out = {cd.value, cd.jH, cd.kV, relief, true, nullptr};
        break;
      }
      ++nested_tries;
      // Components on its H fold over every column where its H relief is too deep.
      const Pick self{sk_.i0 + s, sk_.i0 + e, cd.jH, cd.kV, cd.value, relief, nullptr};
      Socket ch = h_socket(m_, L_, sk_, self);
      ch.corners = 600;  // searched for every corner tried: coarser
      ch.must.assign(size_t(std::max(0, ch.i1 - ch.i0)), 0);
      bool reachable = true;
      for (int c = 0; c < e - s; ++c) {
        if (!over[c]) continue;
        const int i = sk_.i0 + s + c;
        if (i < ch.i0 || i >= ch.i1)
          reachable = false;
        else
          ch.must[i - ch.i0] = 1;
      }
      if (!reachable) continue;
      bool ok = false;
      const std::vector<Pick> kids = SocketSearch(m_, ch, L_).run(lambda_, &ok);
      if (!ok) continue;
      double value = cd.value;
      for (const Pick& q : kids) value += q.value - lambda_, relief = std::max(relief, q.relief);
      out = {value, cd.jH, cd.kV, relief, true, std::make_shared<const std::vector<Pick>>(kids)};
      break;
    }
    // None trims whole (or its hinges miss the target): patches that keep their rectangles.
    if (out.value <= -1e299 && untrimmed) {
      int relief = untrimmed->relief;
      for (int c = s; c < e; ++c) relief = std::max(relief, mt_[size_t(c) * nK_ + untrimmed->b] + 1 - untrimmed->jH);
      out = {untrimmed->value * kUntrimmed, untrimmed->jH, untrimmed->kV, relief, true, nullptr};
    }
    return out;
  }

  // Whether column c's H relief at corner (jH, ks_[b]) is deeper than the cap.
  bool end_over(int c, int b, int jH) const { return mt_[size_t(c) * nK_ + b] + 1 - jH > L_.deepest; }

  // Columns [a, b) hold no column a component must stand on.
  bool free_of_must(int a, int b) const { return must_count_[std::max(0, b)] - must_count_[std::max(0, a)] == 0; }

  std::vector<Pick> dp(double lambda, bool* feasible) {
    // best[t]: the best value of segments within columns [0, t) (-inf: a `must` column there
    // cannot be given one); from[t]: the last one's start.
    constexpr double kNone = -1e300;
    std::vector<double> best(n_ + 1, kNone);
    std::vector<int> from(n_ + 1, -1);
    best[0] = 0;
    for (int e = 1; e <= n_; ++e) {
      if (free_of_must(e - 1, e)) best[e] = best[e - 1], from[e] = -1;
      for (int s = 0; s + L_.wmin <= e; ++s) {
        const Seg& g = at(s, e);
        if (g.value <= -1e299 || (only_measured_ && !g.measured)) continue;
        if (blocked_count_[e] != blocked_count_[s]) continue;
        const int before_end = s == 0 ? 0 : std::max(0, s - L_.gap);
        if (!free_of_must(before_end, s)) continue;
        const double before = s == 0 ? 0 : best[before_end];
        if (before <= kNone / 2) continue;
        const double v = before + g.value - lambda;
        if (v > best[e] + 1e-9) best[e] = v, from[e] = s;
      }
    }
    *feasible = best[n_] > kNone / 2;
    std::vector<Pick> out;
    if (!*feasible) return out;
    for (int e = n_; e > 0;) {
      if (from[e] < 0) {
        --e;
        continue;
      }
      const int s = from[e];
      const Seg& g = at(s, e);
      out.push_back({sk_.i0 + s, sk_.i0 + e, g.jH, g.kV, g.value, g.relief, g.kids});
      e = s == 0 ? 0 : std::max(0, s - L_.gap);
    }
    std::reverse(out.begin(), out.end());
    return out;
  }

  const Model& m_;
  const Socket& sk_;
  const Limits& L_;
  int nJ_ = 0, nK_ = 0, n_ = 0;
  std::vector<int> js_, ks_;  // candidate heights jH and depths kV
  std::vector<float> gain_;   // [(c * nJ + a) * nK + b]
  std::vector<uint8_t> convex_, wall_, foot_;
  std::vector<int> mf_, mt_;
  std::vector<Seg> seg_;
  std::vector<int> must_count_;     // prefix counts of `must` columns
  std::vector<int> blocked_count_;  // and of `blocked` ones
  double lambda_ = 0;
  int measures_ = 0;
  static constexpr int kMeasures = 300;    // segments measured per socket before only those count
  static constexpr int kNestedTries = 12;  // corners of a segment tried with components on them
  // A segment whose patches keep their rectangles (the builder's fallback, said in the report)
  // still carries its reliefs; a little less than one trimmed to the target, so that one wins
  // where both cover about as much.
  static constexpr double kUntrimmed = 0.8;
  bool only_measured_ = false;
  // On the base fold a component whose hinges miss the target is still one (its patches keep
  // their rectangles, said in the report); on a component's fold the pipeline drops it.
  bool loose_ = sk_.parent == 0;
};

double round_mm(double v) { return std::round(v * 100) / 100; }

Proposal search(const Model& m, const Design& d, const Options& o, const Around& around, double lambda,
                double target_height) {
  const PrintParams& p = d.print;
  const double h = m.h;
  Limits L{};
  // A patch as close to the parallel one behind (below) it as T would meet it while folding: the
  // planes' distance shrinks as b sin(theta) and the slabs are T thick.
  L.amin = int(std::ceil((2 * p.T + p.g_f + 0.5) / h));
  L.bmin = L.amin;
  L.wmin = int(std::ceil(std::max(3.0, 4 * p.nozzle) / h));
  L.gap = int(std::ceil((2 * p.g + p.nozzle + 0.2) / h));
  L.margin = int(std::ceil((p.g + p.nozzle + 0.2) / h));
  L.contact = int(std::ceil((p.nozzle + 1.0) / h));
  L.slab = std::max(1, int(std::ceil(p.T / h)));
  // The print is T + the deepest relief tall; a little to spare for the voxels' rounding (the
  // pipeline measures the print and asks again with a lower cap if it is taller).
  L.deepest = int(std::floor((o.ratio_cap * target_height - p.T - 0.2) / h));
  Proposal out;
  out.voxel = h, out.target_height = target_height, out.front_samples = size_t(m.weight);
  if (L.deepest < 1 || m.weight <= 0) return out;

  // The kept components in cells (absolute: x from the base's left end, floors and walls of
  // their folds as the sockets below have them).
  struct Cells {
    int s, e, jH, kV;
    double x0, floor, wall;  // mm
  };
  auto find_kept = [&](int id) -> const Component* {
    for (const Component& c : around.kept)
      if (c.id == id) return &c;
    return nullptr;
  };
  std::vector<std::pair<int, Cells>> kept;  // by id, parents first
  auto kept_cells = [&](int id) -> const Cells* {
    for (const auto& [k, c] : kept)
      if (k == id) return &c;
    return nullptr;
  };
  for (const Component& c : around.kept) {
    double x0 = c.x, floor = 0, wall = 0;
    if (c.parent != 0) {
      const Cells* q = kept_cells(c.parent);
      const Component* pc = find_kept(c.parent);
      if (!q || !pc) continue;  // its parent is not kept: nor is it
      x0 += q->x0;
      floor = c.fold == FoldKind::horizontal ? q->floor + pc->height : q->floor;
      wall = c.fold == FoldKind::horizontal ? q->wall : q->wall + pc->depth;
    }
    // Outward to whole cells: what is blocked for new components covers the kept one.
    kept.emplace_back(
        c.id, Cells{int(std::floor(x0 / h + 1e-6)), int(std::ceil((x0 + c.width) / h - 1e-6)),
                    int(std::lround((floor + c.height) / h)), int(std::lround((wall + c.depth) / h)), x0, floor, wall});
  }
  // The kept components on one fold, as picks; their columns and gaps are blocked in `sk`.
  auto fixed_on = [&](Socket& sk) {
    std::vector<Pick> out;
    sk.blocked.assign(size_t(std::max(0, sk.i1 - sk.i0)), 0);
    for (const Component& c : around.kept) {
      if (c.parent != sk.parent || c.fold != sk.kind()) continue;
      const Cells* q = kept_cells(c.id);
      if (!q) continue;
      out.push_back({q->s, q->e, q->jH, q->kV, 0, 0, nullptr, c.id});
      for (int i = q->s - L.gap; i < q->e + L.gap; ++i)
        if (i >= sk.i0 && i < sk.i1) sk.blocked[size_t(i - sk.i0)] = 1;
    }
    return out;
  };
  auto searched = [&](const Socket& sk) {
    return !around.fold || (around.fold->component == sk.parent && around.fold->kind == sk.kind());
  };

  struct Open {
    Socket sk;
    std::shared_ptr<const std::vector<Pick>> forced;  // its components, found with the parent's
  };
  std::vector<Open> todo;
  Socket root;
  root.i0 = int(std::ceil(1.0 / h)), root.i1 = int(std::floor((d.base.width - 1.0) / h));
  root.jf = 0, root.kw = 0;
  root.jmax = int(std::floor((d.base.height - p.T - 0.5) / h));
  root.kmax = int(std::floor((d.base.depth - p.T - 0.5) / h));
  root.corners = o.corners;
  root.levels = around.fold ? (around.fold->component == 0 ? around.fold_levels : 0) : o.levels;
  todo.push_back({root, nullptr});
  int next_id = 1;
  for (const Component& c : around.kept) next_id = std::max(next_id, c.id + 1);
  double total = 0, deepest = 0;
  for (size_t t = 0; t < todo.size(); ++t) {
    Socket sk = todo[t].sk;
    std::vector<Pick> picks = fixed_on(sk);
    if (todo[t].forced)
      picks.insert(picks.end(), todo[t].forced->begin(), todo[t].forced->end());
    else if (sk.levels >= 1 && searched(sk)) {
      const std::vector<Pick> found = SocketSearch(m, sk, L).run(lambda);
      picks.insert(picks.end(), found.begin(), found.end());
    }
    std::sort(picks.begin(), picks.end(), [](const Pick& a, const Pick& b) { return a.s < b.s; });
    for (const Pick& pk : picks) {
      Planned pl;
      if (const Component* c = pk.kept ? find_kept(pk.kept) : nullptr) {
        pl.c = *c, pl.kept = true;
      } else {
        pl.c.id = next_id++;
        pl.c.parent = sk.parent;
        pl.c.fold = sk.kind();
        pl.c.x = pk.s * h;  // absolute until the end
        pl.c.width = round_mm((pk.e - pk.s) * h);
        pl.c.height = round_mm((pk.jH - sk.jf) * h);
        pl.c.depth = round_mm((pk.kV - sk.kw) * h);
        double own = pk.value;
        if (pk.kids)
          for (const Pick& q : *pk.kids) own -= q.value - lambda;
        pl.gain = own / m.weight;
        pl.relief = pk.relief * h;
        total += own;
        deepest = std::max(deepest, pl.relief);
      }
      for (auto& q : out.components)
        if (q.c.id == sk.parent) q.leaf = false;
      out.components.push_back(pl);
      const bool kept_kids =
          std::any_of(around.kept.begin(), around.kept.end(), [&](const Component& c) { return c.parent == pl.c.id; });
      if (sk.levels > 1 || kept_kids || (around.fold && around.fold->component == pl.c.id)) {
        // On its H fold; and in front of its V plane, on the same floor (one level: what stands
        // on them would meet its blocks).
        Socket ch = h_socket(m, L, sk, pk);
        ch.parent = pl.c.id;
        Socket fr;
        fr.parent = pl.c.id;
        fr.front = true, fr.parent_kV = pk.kV;
        fr.i0 = pk.s + L.margin, fr.i1 = pk.e - L.margin;
        fr.jf = sk.jf, fr.kw = pk.kV, fr.jmax = pk.jH - L.amin, fr.kmax = sk.kmax;
        fr.levels = 1;
        if (around.fold && around.fold->component == pl.c.id)
          (around.fold->kind == FoldKind::horizontal ? ch : fr).levels = around.fold_levels;
        else if (around.fold)
          ch.levels = fr.levels = 0;
        if (pk.kids || ch.i1 - ch.i0 >= L.wmin || kept_kids) todo.push_back({ch, pk.kids});
        if (fr.i1 - fr.i0 >= L.wmin || kept_kids) todo.push_back({fr, nullptr});
      }
    }
  }
  // Offsets from the parent's left end; sizes to 0.01 mm.
  std::map<int, double> x0;
  for (auto& q : out.components)
    if (!q.kept) x0[q.c.id] = q.c.x;
  for (const auto& [id, q] : kept) x0[id] = q.x0;
  for (auto& q : out.components)
    if (!q.kept) q.c.x = round_mm(q.c.x - (q.c.parent == 0 ? 0 : x0[q.c.parent]));
  out.front = total / m.weight;
  out.relief = deepest;
  return out;
}

}  // namespace

Proposal propose(const Design& d, const Mesh& target, const Options& o, const Around& around) {
  const Model m = build_model(d, target, o);
  const double th = height_in_base(vertex_bounds(target), d.base);
  // Fewer components at equal coverage: each must add more than lambda; raised until the
  // tree has at most max_components.
  double lambda = 0.002 * m.weight;
  Proposal best;
  for (int round = 0; round < 30; ++round) {
    best = search(m, d, o, around, lambda, th);
    const auto fresh =
        std::count_if(best.components.begin(), best.components.end(), [](const Planned& q) { return !q.kept; });
    if (fresh <= o.max_components) break;
    lambda *= 1.5;
  }
  if (o.bound) best.bound = staircase_bound(m, o.ratio_cap * th - d.print.T, 1.0, d.print.T);
  return best;
}

}  // namespace popup90::layout
