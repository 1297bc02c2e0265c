// The per-slab optimal staircase (autolayout-notes §4.9): an upper bound on the front coverage of
// any component tree whose reliefs keep the print-height cap.
//
// In one x-slab every tree is a monotone staircase from the floor's front edge to the wall's top:
// treads (H planes) and risers (V planes), the risers nearer the wall the higher they stand.
// Give each row r the depth k(r) of the riser it meets going back. A sample of row r at depth c in
// front of it is covered by that riser's relief if c < k(r) + D (D: the deepest relief the cap
// allows, and the tolerance), or by the relief of the tread under it if that tread is less than D
// below: the treads over depths [k(r), k(r - D)) are (the staircase passes height r - D at depth
// k(r - D)). So row r covers [k(r) - tol, max(k(r) + D, k(r - D))); the wall (k = 0) carries no
// relief, the floor neither, but the first riser may stand at the floor's front edge: rows below
// D cover everything in front of their riser. That couples each row with the one D below only;
// keeping the risers monotone along each chain r, r + D, r + 2D, ... and not across chains makes
// the chains independent: a DP over each chain's rows with the riser's depth as state. Dropping
// constraints only raises the optimum, and slabs are independent (a tree is one staircase over
// each component's width): the sum bounds every tree.
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "voxel_model.hpp"

namespace popup90::layout {

double staircase_bound(const Model& m, double relief_mm, double tolerance_mm, double slab_mm) {
  if (m.weight <= 0) return 0;
  const int nj = m.nj, nk = m.nk;
  const double h = m.h;
  const int tc = int(std::ceil((slab_mm + tolerance_mm) / h));  // a patch's tolerance behind it
  const int D = std::max(tc, int(std::ceil((std::max(0.0, relief_mm) + tolerance_mm) / h)));
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  std::vector<double> suf(nk + 1), V(nk + 1), W(nk + 1), tail(nk + 2);
  double total = 0;
  for (int i = 0; i < m.nx; ++i)
    for (int r0 = 0; r0 < std::min(D, nj); ++r0) {
      // suf[c]: the row's samples at depths >= c.
      auto load = [&](int r) {
        suf[nk] = 0;
        for (int c = nk - 1; c >= 0; --c) suf[c] = suf[c + 1] + m.w[m.cell(i, r, c)];
      };
      load(r0);
      for (int k = 0; k <= nk; ++k) V[k] = suf[std::max(0, k - tc)];
      for (int r = r0 + D; r < nj; r += D) {
        load(r);
        // W[k] = max over kp >= k of V[kp] + samples in [k - tc, max(k + Dk, kp)).
        tail[nk + 1] = kNone;
        for (int kp = nk; kp >= 0; --kp) tail[kp] = std::max(tail[kp + 1], V[kp] - suf[kp]);
        std::deque<int> win;  // kp in [k, k + Dk], V descending
        int next = nk;        // the next kp to enter the window
        for (int k = nk; k >= 0; --k) {
          const int dk = k == 0 ? tc : D, hi = std::min(nk, k + dk);
          for (; next >= k; --next) {
            while (!win.empty() && V[win.back()] <= V[next]) win.pop_back();
            win.push_back(next);
          }
          while (!win.empty() && win.front() > hi) win.pop_front();
          double best = V[win.front()] - suf[hi];
          if (hi + 1 <= nk) best = std::max(best, tail[hi + 1]);
          W[k] = suf[std::max(0, k - tc)] + best;
        }
        V.swap(W);
      }
      total += *std::max_element(V.begin(), V.end());
    }
  return std::min(1.0, total / m.weight);
}

}  // namespace popup90::layout
