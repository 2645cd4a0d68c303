#include "trigrasp/planner/independent_regions.hpp"

#include "trigrasp/planner/force_closure.hpp"

#include <algorithm>
#include <array>
#include <numeric>
#include <tuple>

namespace trigrasp {
namespace {

// The longest cyclic run of true entries; ties go to the smallest first index.
CyclicInterval LongestRun(const std::vector<bool>& ok) {
  const int n = static_cast<int>(ok.size());
  if (std::all_of(ok.begin(), ok.end(), [](bool b) { return b; })) return {0, n};
  CyclicInterval best{0, 0};
  for (int k = 0; k < n; ++k) {
    if (!ok[static_cast<size_t>(k)] || ok[static_cast<size_t>(Wrap(k - 1, n))]) continue;  // not a run start
    int count = 0;
    while (ok[static_cast<size_t>((k + count) % n)]) ++count;
    if (count > best.count || (count == best.count && best.count > 0 && k < best.first)) best = {k, count};
  }
  return best;
}

// Samples k outside I and J that give force closure with every pair of I x J.
std::vector<bool> ThirdContacts(const FcEvaluator& fc, const CyclicInterval& I, const CyclicInterval& J) {
  const int n = fc.size();
  std::vector<bool> ok(static_cast<size_t>(n), true);
  for (int k = 0; k < n; ++k) {
    if (I.contains(k, n) || J.contains(k, n)) {
      ok[static_cast<size_t>(k)] = false;
      continue;
    }
    for (int a = 0; a < I.count && ok[static_cast<size_t>(k)]; ++a) {
      for (int b = 0; b < J.count; ++b) {
        if (!fc(I.at(a, n), J.at(b, n), k)) {
          ok[static_cast<size_t>(k)] = false;
          break;
        }
      }
    }
  }
  return ok;
}

int MinRegion(const CyclicInterval& I, const CyclicInterval& J, const CyclicInterval& K) {
  return std::min({I.count, J.count, K.count});
}

// The maximal cyclic runs of true entries.
std::vector<CyclicInterval> TrueRuns(const std::vector<bool>& ok) {
  const int n = static_cast<int>(ok.size());
  std::vector<CyclicInterval> runs;
  if (std::all_of(ok.begin(), ok.end(), [](bool b) { return b; })) return {CyclicInterval{0, n}};
  for (int k = 0; k < n; ++k) {
    if (!ok[static_cast<size_t>(k)] || ok[static_cast<size_t>(Wrap(k - 1, n))]) continue;
    int count = 0;
    while (ok[static_cast<size_t>((k + count) % n)]) ++count;
    runs.push_back({k, count});
  }
  return runs;
}

// Clears ok[k] for the k of run whose triples (x, y, k), x in X, y in Y, are
// not all force closure: the same result as testing every triple, found by
// CertifyBox on the whole run and on halves only where it fails.
void KeepClosing(const FcEvaluator& fc, const CyclicInterval& X, const CyclicInterval& Y, const CyclicInterval& run,
                 std::vector<bool>& ok) {
  const int n = fc.size();
  if (static_cast<long long>(X.count) * Y.count * run.count <= 64) {  // small: test directly
    for (int c = 0; c < run.count; ++c) {
      const int k = run.at(c, n);
      for (int a = 0; a < X.count && ok[static_cast<size_t>(k)]; ++a) {
        for (int b = 0; b < Y.count; ++b) {
          if (!fc(X.at(a, n), Y.at(b, n), k)) {
            ok[static_cast<size_t>(k)] = false;
            break;
          }
        }
      }
    }
    return;
  }
  if (CertifyBox(fc, X, Y, run).all_force_closure) return;
  if (run.count == 1) {
    ok[static_cast<size_t>(run.first)] = false;
    return;
  }
  const int half = run.count / 2;
  KeepClosing(fc, X, Y, {run.first, half}, ok);
  KeepClosing(fc, X, Y, {(run.first + half) % n, run.count - half}, ok);
}

// The regions must be disjoint: a shared sample would be two fingers at one place.
bool Disjoint(const IndependentRegions& g, int n) {
  for (int a = 0; a < g.I.count; ++a) {
    const int i = g.I.at(a, n);
    if (g.J.contains(i, n) || g.K.contains(i, n)) return false;
  }
  for (int b = 0; b < g.J.count; ++b) {
    if (g.K.contains(g.J.at(b, n), n)) return false;
  }
  return true;
}

bool CertifyByBoxes(const FcEvaluator& fc, IndependentRegions& grasp) {
  grasp.verified = false;
  grasp.checked_triples = 0;
  grasp.exact_tests = 0;
  if (grasp.I.count == 0 || grasp.J.count == 0 || grasp.K.count == 0) return false;
  if (!Disjoint(grasp, fc.size())) return false;
  const BoxCertificate cert = CertifyBox(fc, grasp.I, grasp.J, grasp.K);
  grasp.checked_triples = cert.certified_triples;
  grasp.exact_tests = cert.exact_tests;
  grasp.verified = cert.all_force_closure;
  return grasp.verified;
}

IndependentRegions Grow(const FcEvaluator& fc, const Partition& partition, int cell_index);

}  // namespace

CyclicInterval FindThirdRegion(const Object& object, double mu, const CyclicInterval& I, const CyclicInterval& J) {
  return LongestRun(ThirdContacts(FcEvaluator(object, mu), I, J));
}

IndependentRegions GrowRegions(const Object& object, double mu, const Partition& partition, int cell_index) {
  return Grow(FcEvaluator(object, mu), partition, cell_index);
}

namespace {

IndependentRegions Grow(const FcEvaluator& fc, const Partition& partition, int cell_index) {
  const int n = fc.size();
  const Cell& cell = partition.cells.at(static_cast<size_t>(cell_index));
  const bool diagonal = cell.i == cell.j;
  IndependentRegions g;
  g.cell_index = cell_index;
  g.cell_c = cell.c;
  // Step 1: the middle of the cell (its two ends for a diagonal cell, where
  // I and J share a run and must stay apart).
  g.I = {diagonal ? cell.i.first : cell.i.middle(n), 1};
  g.J = {diagonal ? cell.j.last(n) : cell.j.middle(n), 1};
  if (g.I.first == g.J.first) return g;  // a one-sample diagonal cell
  std::vector<bool> ok = ThirdContacts(fc, g.I, g.J);
  g.K = LongestRun(ok);
  g.min_region = MinRegion(g.I, g.J, g.K);

  // Steps 2-4: one-sample extensions of I or J inside the cell. Extending I
  // by x keeps the third contacts k that also close with (x, j) for every j
  // in J, so only the surviving k are tested.
  for (;;) {
    struct Candidate {
      CyclicInterval I, J, K;
      std::vector<bool> ok;
    };
    std::vector<Candidate> candidates;
    for (int which = 0; which < 4; ++which) {
      const bool grow_i = which < 2;
      const bool at_front = which % 2 == 0;
      const CyclicInterval& run = grow_i ? cell.i : cell.j;
      CyclicInterval grown = grow_i ? g.I : g.J;
      const CyclicInterval& other = grow_i ? g.J : g.I;
      if (grown.count >= run.count) continue;
      const int x = at_front ? Wrap(grown.first - 1, n) : (grown.first + grown.count) % n;
      if (!run.contains(x, n) || other.contains(x, n)) continue;
      if (at_front) grown.first = x;
      ++grown.count;
      Candidate cand{grow_i ? grown : g.I, grow_i ? g.J : grown, {}, ok};
      cand.ok[static_cast<size_t>(x)] = false;
      // Runs of third contacts shorter than the current shortest region can
      // only shrink and min_region never decreases, so they can never give
      // an accepted step's K: drop them untested (the greedy choice is
      // unchanged; see the comment above LongestRun for ties).
      for (const CyclicInterval& run : TrueRuns(cand.ok)) {
        if (run.count < g.min_region) {
          for (int c = 0; c < run.count; ++c) cand.ok[static_cast<size_t>(run.at(c, n))] = false;
        } else {
          KeepClosing(fc, {x, 1}, other, run, cand.ok);
        }
      }
      cand.K = LongestRun(cand.ok);
      candidates.push_back(std::move(cand));
    }
    const Candidate* best = nullptr;
    for (const auto& c : candidates) {
      if (best == nullptr) {
        best = &c;
        continue;
      }
      const int m = MinRegion(c.I, c.J, c.K), mb = MinRegion(best->I, best->J, best->K);
      const int t = c.I.count + c.J.count + c.K.count, tb = best->I.count + best->J.count + best->K.count;
      if (m > mb || (m == mb && t > tb)) best = &c;
    }
    if (best == nullptr || MinRegion(best->I, best->J, best->K) < g.min_region) break;
    g.I = best->I;
    g.J = best->J;
    g.K = best->K;
    ok = best->ok;
    g.min_region = MinRegion(g.I, g.J, g.K);
  }
  return g;
}

}  // namespace

bool CertifyGrasp(const Object& object, double mu, IndependentRegions& grasp) {
  const FcEvaluator fc(object, mu);
  const int n = object.size();
  grasp.verified = false;
  grasp.checked_triples = 0;
  grasp.exact_tests = 0;
  if (grasp.I.count == 0 || grasp.J.count == 0 || grasp.K.count == 0) return false;
  if (!Disjoint(grasp, n)) return false;
  for (int a = 0; a < grasp.I.count; ++a) {
    for (int b = 0; b < grasp.J.count; ++b) {
      for (int c = 0; c < grasp.K.count; ++c) {
        ++grasp.checked_triples;
        ++grasp.exact_tests;
        if (!fc(grasp.I.at(a, n), grasp.J.at(b, n), grasp.K.at(c, n))) return false;
      }
    }
  }
  grasp.verified = true;
  return true;
}

bool CertifyGraspByBoxes(const Object& object, double mu, IndependentRegions& grasp) {
  return CertifyByBoxes(FcEvaluator(object, mu), grasp);
}

std::vector<IndependentRegions> FindIndependentRegions(const Object& object, double mu, const Partition& partition,
                                                       const RegionOptions& options) {
  std::vector<int> order(partition.cells.size());
  std::iota(order.begin(), order.end(), 0);
  int max_c = 0;
  for (const auto& c : partition.cells) max_c = std::max(max_c, c.c);
  if (max_c == 0) return {};
  const int n = partition.n;
  auto shortest_edge = [&](int x) {
    const Cell& c = partition.cells[static_cast<size_t>(x)];
    return std::min(c.i.count, c.j.count);
  };
  // Cells of maximum C, those with the longest shortest edge first (Section III-B).
  order.erase(std::remove_if(order.begin(), order.end(),
                             [&](int x) { return partition.cells[static_cast<size_t>(x)].c != max_c; }),
              order.end());
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return shortest_edge(a) > shortest_edge(b); });
  if (static_cast<int>(order.size()) > options.max_cells) order.resize(static_cast<size_t>(options.max_cells));

  const FcEvaluator fc(object, mu);
  std::vector<IndependentRegions> grasps;
  for (int x : order) {
    IndependentRegions g = Grow(fc, partition, x);
    if (!CertifyByBoxes(fc, g)) continue;
    // The same three regions can grow from two cells: keep the first.
    auto key = [n](const IndependentRegions& h) {
      std::array<std::pair<int, int>, 3> k{{{h.I.first, h.I.count}, {h.J.first, h.J.count}, {h.K.first, h.K.count}}};
      std::sort(k.begin(), k.end());
      (void)n;
      return k;
    };
    const bool seen =
        std::any_of(grasps.begin(), grasps.end(), [&](const IndependentRegions& h) { return key(h) == key(g); });
    if (!seen) grasps.push_back(g);
  }
  std::stable_sort(grasps.begin(), grasps.end(), [](const IndependentRegions& a, const IndependentRegions& b) {
    const int ta = a.I.count + a.J.count + a.K.count, tb = b.I.count + b.J.count + b.K.count;
    return std::tie(a.min_region, ta) > std::tie(b.min_region, tb);
  });
  if (static_cast<int>(grasps.size()) > options.max_grasps) grasps.resize(static_cast<size_t>(options.max_grasps));
  return grasps;
}

}  // namespace trigrasp
