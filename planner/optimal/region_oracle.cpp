#include "trigrasp/planner/region_oracle.hpp"

#include "trigrasp/planner/object.hpp"

#include <algorithm>
#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

namespace trigrasp {
namespace {

// Starts of a box whose every run has at least min_region samples, with an
// upper bound on the total of any passing box at those starts.
struct Candidate {
  int bound = 0;
  std::int16_t s0 = 0, s1 = 0, s2 = 0;
};

}  // namespace

TripleCounts::TripleCounts(int n, const std::function<bool(int, int, int)>& marked, bool diagonals)
    : n_(n), stride_(n + 1), sums_(static_cast<size_t>(stride_) * stride_ * stride_, 0) {
  const int d = diagonals ? 0 : 1;
  for (int i = 0; i < n; ++i) {
    for (int j = i + d; j < n; ++j) {
      for (int k = j + d; k < n; ++k) {
        if (!marked(i, j, k)) continue;
        // marked is symmetric: one call fills all six orderings.
        for (const auto& [a, b, c] : {std::tuple{i, j, k}, std::tuple{i, k, j}, std::tuple{j, i, k},
                                      std::tuple{j, k, i}, std::tuple{k, i, j}, std::tuple{k, j, i}})
          cell(a + 1, b + 1, c + 1) = 1;
      }
    }
  }
  for (int i = 1; i <= n; ++i) {
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) cell(i, j, k) += cell(i - 1, j, k);
  }
  for (int i = 0; i <= n; ++i) {
    for (int j = 1; j <= n; ++j)
      for (int k = 0; k <= n; ++k) cell(i, j, k) += cell(i, j - 1, k);
  }
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j)
      for (int k = 1; k <= n; ++k) cell(i, j, k) += cell(i, j, k - 1);
  }
}

std::int32_t TripleCounts::Count(int a0, int b0, int a1, int b1, int a2, int b2) const {
  const int x[2] = {a0, b0 + 1}, y[2] = {a1, b1 + 1}, z[2] = {a2, b2 + 1};
  std::int32_t sum = 0;
  for (int p = 0; p < 2; ++p) {
    for (int q = 0; q < 2; ++q) {
      for (int r = 0; r < 2; ++r) {
        const std::int32_t v = at(x[p], y[q], z[r]);
        sum += ((p + q + r) % 2 == 1) ? v : -v;
      }
    }
  }
  return sum;
}

bool TripleCounts::NoneMarked(int s0, int e0, int s1, int e1, int s2, int e2) const {
  if (e2 < n_) return Count(s0, e0, s1, e1, s2, e2) == 0;
  return Count(s0, e0, s1, e1, s2, n_ - 1) == 0 && Count(s0, e0, s1, e1, 0, e2 - n_) == 0;
}

std::int64_t TripleCounts::Count(const CyclicInterval& a, const CyclicInterval& b, const CyclicInterval& c) const {
  // Each run as at most two ranges without wrap.
  auto split = [&](const CyclicInterval& r, std::array<std::array<int, 2>, 2>& out) {
    if (r.count <= 0) return 0;
    const int last = r.first + std::min(r.count, n_) - 1;
    if (last < n_) {
      out[0] = {r.first, last};
      return 1;
    }
    out[0] = {r.first, n_ - 1};
    out[1] = {0, last - n_};
    return 2;
  };
  std::array<std::array<int, 2>, 2> ra{}, rb{}, rc{};
  const int na = split(a, ra), nb = split(b, rb), nc = split(c, rc);
  std::int64_t sum = 0;
  for (int p = 0; p < na; ++p) {
    for (int q = 0; q < nb; ++q)
      for (int r = 0; r < nc; ++r) sum += Count(ra[p][0], ra[p][1], rb[q][0], rb[q][1], rc[r][0], rc[r][1]);
  }
  return sum;
}

RegionOptimum BruteForceOptimalRegions(int n, const std::function<bool(int, int, int)>& pred) {
  if (n < 3 || n > 400) throw InputError("BruteForceOptimalRegions: n must be in [3, 400], got " + std::to_string(n));
  const TripleCounts fails(n, [&](int i, int j, int k) { return !pred(i, j, k); });
  // Every disjoint triple of runs is one box: runs ordered by their first
  // sample s0 < s1 < s2, ends e0 < s1, e1 < s2, e2 < s0 + n (only the third
  // run can wrap). The runs of length m from given starts: the cube.
  auto cube_passes = [&](int s0, int s1, int s2, int m) {
    return s1 - s0 >= m && s2 - s1 >= m && s0 + n - s2 >= m &&
           fails.NoneMarked(s0, s0 + m - 1, s1, s1 + m - 1, s2, s2 + m - 1);
  };

  // The best shortest region: a passing box contains the passing cube of its
  // shortest side at the same starts, so the best cube side is the optimum.
  int m = 0;
  for (int s0 = 0; s0 < n; ++s0) {
    for (int s1 = s0 + 1; s1 < n; ++s1) {
      for (int s2 = s1 + 1; s2 < n; ++s2)
        while (cube_passes(s0, s1, s2, m + 1)) ++m;
    }
  }
  RegionOptimum best;
  if (m == 0) return best;
  best.min_region = m;

  // Starts where the cube of side m passes, each with the bound
  // sum over runs of (the longest that run can be with the others at m):
  // every passing box there is a superset of the cube, so each run is
  // within its own bound.
  std::vector<Candidate> candidates;
  for (int s0 = 0; s0 < n; ++s0) {
    for (int s1 = s0 + 1; s1 < n; ++s1) {
      for (int s2 = s1 + 1; s2 < n; ++s2) {
        if (!cube_passes(s0, s1, s2, m)) continue;
        const int c0 = s0 + m - 1, c1 = s1 + m - 1, c2 = s2 + m - 1;
        int e0 = c0, e1 = c1, e2 = c2;
        while (e0 + 1 < s1 && fails.NoneMarked(s0, e0 + 1, s1, c1, s2, c2)) ++e0;
        while (e1 + 1 < s2 && fails.NoneMarked(s0, c0, s1, e1 + 1, s2, c2)) ++e1;
        while (e2 + 1 < s0 + n && fails.NoneMarked(s0, c0, s1, c1, s2, e2 + 1)) ++e2;
        const int bound = (e0 - s0 + 1) + (e1 - s1 + 1) + (e2 - s2 + 1);
        candidates.push_back(
            {bound, static_cast<std::int16_t>(s0), static_cast<std::int16_t>(s1), static_cast<std::int16_t>(s2)});
      }
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.bound > b.bound; });

  // Staircase per starts: an optimal box has e2 as large as the runs I, J
  // allow (else it would not be optimal), and that largest e2 never grows
  // when e0 or e1 grows.
  std::array<int, 6> first_box{};  // starts then ends of the earliest optimal box
  for (const Candidate& c : candidates) {
    if (c.bound < best.total) break;  // sorted: no later candidate reaches the total
    const int s0 = c.s0, s1 = c.s1, s2 = c.s2;
    int e2_top = s0 + n - 1;
    for (int e0 = s0 + m - 1; e0 < s1; ++e0) {
      int e2 = e2_top;
      bool any = false;
      for (int e1 = s1 + m - 1; e1 < s2; ++e1) {
        while (e2 >= s2 + m - 1 && !fails.NoneMarked(s0, e0, s1, e1, s2, e2)) --e2;
        if (e2 < s2 + m - 1) break;
        if (!any) e2_top = e2;  // the largest e2 at the next e0 is no larger
        any = true;
        const int total = (e0 - s0 + 1) + (e1 - s1 + 1) + (e2 - s2 + 1);
        const std::array<int, 6> box{s0, s1, s2, e0, e1, e2};
        if (total > best.total) {
          best.total = total;
          best.boxes = 1;
          first_box = box;
        } else if (total == best.total) {
          ++best.boxes;
          first_box = std::min(first_box, box);
        }
      }
      if (!any) break;  // I too long for J and K of length m
    }
  }
  for (int r = 0; r < 3; ++r) best.regions[r] = {first_box[r], first_box[r + 3] - first_box[r] + 1};
  best.regions[2].first %= n;
  return best;
}

}  // namespace trigrasp
