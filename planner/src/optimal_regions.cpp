#include "trigrasp/planner/optimal_regions.hpp"

#include <algorithm>
#include <array>
#include <optional>
#include <queue>
#include <cstdint>
#include <string>
#include <unordered_map>

namespace trigrasp {
namespace {

// Positions are unrolled: region r covers samples start_r .. end_r
// (inclusive, taken modulo n). Canonical order of a region triple:
// 0 <= start_0 < start_1 < start_2 < n, end_0 < start_1, end_1 < start_2,
// end_2 < start_0 + n, so every set of three disjoint runs has exactly one
// representation.
struct Range {
  int lo = 0;
  int hi = 0;
  int width() const { return hi - lo + 1; }
  bool operator==(const Range&) const = default;
};

using Runs = std::array<CyclicInterval, 3>;

CyclicInterval RunOf(int begin, int end, int n) {
  return CyclicInterval{((begin % n) + n) % n, end - begin + 1};
}

bool Intersects(const CyclicInterval& a, const CyclicInterval& b, int n) {
  if (a.count == 0 || b.count == 0) return false;
  return a.contains(b.first, n) || b.contains(a.first, n);
}

// Enclosures of the wrenches of any cyclic run of samples, from a segment
// tree over the samples (O(log n) hulls per run).
class EnclosureTree {
 public:
  explicit EnclosureTree(const FcEvaluator& fc) : n_(fc.size()) {
    while (size_ < n_) size_ *= 2;
    tree_.resize(2 * static_cast<size_t>(size_));
    for (int i = 0; i < size_; ++i) tree_[static_cast<size_t>(size_ + i)] = EncloseSample(fc, std::min(i, n_ - 1));
    for (int v = size_ - 1; v >= 1; --v) tree_[static_cast<size_t>(v)] = Hull(tree_[2 * static_cast<size_t>(v)], tree_[2 * static_cast<size_t>(v) + 1]);
  }
  // Samples first .. first + count - 1 (mod n), 1 <= count <= n.
  WrenchEnclosure Run(int first, int count) const {
    const int end = first + count;
    if (end <= n_) return Query(first, end);
    return Hull(Query(first, n_), Query(0, end - n_));
  }

 private:
  WrenchEnclosure Query(int l, int r) const {  // [l, r), l < r
    std::optional<WrenchEnclosure> acc;
    auto add = [&](int v) { acc = acc ? Hull(*acc, tree_[static_cast<size_t>(v)]) : tree_[static_cast<size_t>(v)]; };
    for (l += size_, r += size_; l < r; l /= 2, r /= 2) {
      if (l & 1) add(l++);
      if (r & 1) add(--r);
    }
    return *acc;
  }
  int n_;
  int size_ = 1;
  std::vector<WrenchEnclosure> tree_;
};

// Exact "does every triple of the box pass?" with memory: a box is covered
// by the 8 triples of its runs' two overlapping power-of-two blocks
// (as in a sparse table), and each block triple is decided once, by
// interval bounds or by halving its longest block down to single triples.
// The branch and bound asks about many overlapping boxes, which share
// most of their block triples.
class BlockCertifier {
 public:
  // budget: block triples it may decide before it gives up (<= 0: no limit).
  BlockCertifier(const GraspPredicate& pred, long long budget)
      : pred_(pred), n_(pred.size()), budget_(budget), plain_(pred.plain()) {
    if (!pred.shifts().empty()) framed_.emplace(pred.framed());
    memo_.reserve(1 << 16);
  }

  long long decisions() const { return decisions_; }
  bool exhausted() const { return exhausted_; }
  // AllPass without the budget (for the final certificates); the budget
  // and its state are kept for later searches.
  bool AllPassUnlimited(const Runs& r) {
    const long long saved = budget_;
    const bool was_exhausted = exhausted_;
    budget_ = 0;
    exhausted_ = false;
    const bool pass = AllPass(r);
    budget_ = saved;
    exhausted_ = was_exhausted || (budget_ > 0 && decisions_ >= budget_);
    return pass;
  }

  // Exact, unless exhausted() turns true during the call (then false).
  bool AllPass(const Runs& r) {
    std::array<std::array<Block, 2>, 3> cover;
    for (size_t a = 0; a < 3; ++a) {
      int k = 0;
      while ((2 << k) <= r[a].count) ++k;
      cover[a][0] = Block{r[a].first, k};
      cover[a][1] = Block{(r[a].first + r[a].count - (1 << k)) % n_, k};
    }
    for (const Block& x : cover[0]) {
      for (const Block& y : cover[1]) {
        for (const Block& z : cover[2]) {
          if (!Decide(x, y, z)) return false;
        }
      }
    }
    return true;
  }

 private:
  struct Block {
    int first = 0;  // 0-based sample
    int log2 = 0;   // 2^log2 samples
    std::uint32_t Key() const { return static_cast<std::uint32_t>(first) << 5 | static_cast<std::uint32_t>(log2); }
  };
  struct KeyHash {
    size_t operator()(const std::array<std::uint32_t, 3>& k) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ULL;
      for (std::uint32_t x : k) h = (h ^ x) * 0xff51afd7ed558ccdULL;
      return static_cast<size_t>(h ^ (h >> 29));
    }
  };

  bool Decide(Block a, Block b, Block c) {
    // The predicate is symmetric: one entry per unordered block triple.
    if (a.Key() > b.Key()) std::swap(a, b);
    if (b.Key() > c.Key()) std::swap(b, c);
    if (a.Key() > b.Key()) std::swap(a, b);
    const int volume_log2 = a.log2 + b.log2 + c.log2;
    if (volume_log2 <= 3) {
      for (int x = 0; x < (1 << a.log2); ++x)
        for (int y = 0; y < (1 << b.log2); ++y)
          for (int z = 0; z < (1 << c.log2); ++z)
            if (!pred_((a.first + x) % n_, (b.first + y) % n_, (c.first + z) % n_)) return false;
      return true;
    }
    const std::array<std::uint32_t, 3> key = {a.Key(), b.Key(), c.Key()};
    if (const auto it = memo_.find(key); it != memo_.end()) return it->second;
    if (budget_ > 0 && decisions_ >= budget_) {
      exhausted_ = true;
      return false;  // not memoised: unknown, not failed
    }
    ++decisions_;
    bool result = false;
    switch (Bound(a, b, c)) {
      case BoxVerdict::kAllPass:
        result = true;
        break;
      case BoxVerdict::kNonePass:
        result = false;
        break;
      case BoxVerdict::kUnsure: {
        Block* longest = &a;
        if (b.log2 > longest->log2) longest = &b;
        if (c.log2 > longest->log2) longest = &c;
        const Block whole = *longest;
        const Block low{whole.first, whole.log2 - 1};
        const Block high{(whole.first + (1 << (whole.log2 - 1))) % n_, whole.log2 - 1};
        *longest = low;
        result = Decide(a, b, c);
        if (result) {
          *longest = high;
          result = Decide(a, b, c);
        }
        break;
      }
    }
    if (exhausted_) return false;  // a part is unknown
    memo_.emplace(key, result);
    return result;
  }

  // All evaluators of the predicate: every one must pass every triple.
  BoxVerdict Bound(const Block& a, const Block& b, const Block& c) const {
    auto run = [&](const EnclosureTree& t, const Block& x) { return t.Run(x.first, 1 << x.log2); };
    bool unsure = false;
    const BoxVerdict plain = BoundTriple(run(plain_, a), run(plain_, b), run(plain_, c));
    if (plain == BoxVerdict::kNonePass) return plain;
    unsure |= plain == BoxVerdict::kUnsure;
    if (framed_) {
      const WrenchEnclosure ea = run(*framed_, a), eb = run(*framed_, b), ec = run(*framed_, c);
      for (const Eigen::Vector3d& v : pred_.shifts()) {
        const BoxVerdict f = BoundTriple(ShiftEnclosure(ea, v), ShiftEnclosure(eb, v), ShiftEnclosure(ec, v));
        if (f == BoxVerdict::kNonePass) return f;
        unsure |= f == BoxVerdict::kUnsure;
      }
    }
    return unsure ? BoxVerdict::kUnsure : BoxVerdict::kAllPass;
  }

  const GraspPredicate& pred_;
  int n_;
  long long budget_;
  long long decisions_ = 0;
  bool exhausted_ = false;
  EnclosureTree plain_;
  std::optional<EnclosureTree> framed_;
  std::unordered_map<std::array<std::uint32_t, 3>, bool, KeyHash> memo_;
};

// The searches share the predicate, the budget and the earlier grasps.
class Search {
 public:
  Search(const GraspPredicate& pred, long long budget) : pred_(pred), n_(pred.size()), certifier_(pred, budget) {}

  int n() const { return n_; }
  long long nodes() const { return nodes_; }
  long long decisions() const { return certifier_.decisions(); }
  bool exhausted() const { return certifier_.exhausted(); }
  void Exclude(const Runs& r) { excluded_.push_back(r); }

  // Whether every member of a node would share a triple with an earlier
  // grasp (its core does), or whether one box does.
  bool Excluded(const Runs& r) const {
    return std::any_of(excluded_.begin(), excluded_.end(), [&](const Runs& e) { return RegionsOverlap(r, e, n_); });
  }

  // Whether every triple of the box passes: a few single triples first
  // (most failing boxes fail at a corner or the centre), then the exact
  // certificate. Counts one node per call; false once the budget is spent.
  bool AllPass(const Runs& r) {
    if (exhausted()) return false;
    ++nodes_;
    auto probe = [&](const CyclicInterval& c, int which) {
      return which == 0 ? c.first : which == 1 ? c.last(n_) : c.middle(n_);
    };
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        for (int c = 0; c < 3; ++c) {
          if (!pred_(probe(r[0], a), probe(r[1], b), probe(r[2], c))) return false;
        }
      }
    }
    return certifier_.AllPass(r);
  }

  // The exact certificate of a final grasp, whatever the budget.
  bool Certify(const Runs& r) { return certifier_.AllPassUnlimited(r); }

 private:
  const GraspPredicate& pred_;
  int n_;
  long long nodes_ = 0;
  BlockCertifier certifier_;
  std::vector<Runs> excluded_;
};

// ---- Phase 1: cubes of side L over ranges of start samples. ----

using Starts = std::array<Range, 3>;

// Tightens the start ranges to the members that can be canonical; false
// when none is left.
bool PropagateCube(Starts& s, int L, int n) {
  for (int round = 0; round < 16; ++round) {
    const Starts old = s;
    s[0].lo = std::max({s[0].lo, 0, s[2].lo + L - n});
    s[1].lo = std::max(s[1].lo, s[0].lo + L);
    s[2].lo = std::max(s[2].lo, s[1].lo + L);
    s[2].hi = std::min({s[2].hi, n - 1, s[0].hi + n - L});
    s[1].hi = std::min(s[1].hi, s[2].hi - L);
    s[0].hi = std::min(s[0].hi, s[1].hi - L);
    for (const Range& r : s) {
      if (r.lo > r.hi) return false;
    }
    if (s == old) break;
  }
  return true;
}

bool CanonicalCube(int s0, int s1, int s2, int L, int n) {
  return 0 <= s0 && s0 + L <= s1 && s1 + L <= s2 && s2 < n && s2 + L <= s0 + n;
}

Runs CubeRuns(int s0, int s1, int s2, int L, int n) {
  return {RunOf(s0, s0 + L - 1, n), RunOf(s1, s1 + L - 1, n), RunOf(s2, s2 + L - 1, n)};
}

// Depth-first over start ranges. Stops at the first passing cube unless
// seeds is given, in which case it collects every node all of whose cubes
// pass (they seed phase 2).
bool SearchCubes(Search& search, Starts s, int L, std::array<int, 3>* found, std::vector<Starts>* seeds) {
  const int n = search.n();
  if (search.exhausted() || !PropagateCube(s, L, n)) return false;
  // Every member contains the core (widths never exceed L here).
  const Runs core = {RunOf(s[0].hi, s[0].lo + L - 1, n), RunOf(s[1].hi, s[1].lo + L - 1, n),
                     RunOf(s[2].hi, s[2].lo + L - 1, n)};
  if (search.Excluded(core)) return false;
  if (!search.AllPass(core)) return false;
  const bool leaf = s[0].width() == 1 && s[1].width() == 1 && s[2].width() == 1;
  const Runs union_box = {RunOf(s[0].lo, s[0].hi + L - 1, n), RunOf(s[1].lo, s[1].hi + L - 1, n),
                          RunOf(s[2].lo, s[2].hi + L - 1, n)};
  if (leaf || search.AllPass(union_box)) {
    if (seeds) {
      seeds->push_back(s);
      return false;
    }
    const int s0 = s[0].lo, s1 = s[1].lo, s2 = s[2].lo;
    if (CanonicalCube(s0, s1, s2, L, n) && !search.Excluded(CubeRuns(s0, s1, s2, L, n))) {
      *found = {s0, s1, s2};
      return true;
    }
    if (leaf) return false;
  }
  if (search.exhausted()) return false;
  int widest = 0;
  for (int r = 1; r < 3; ++r) {
    if (s[static_cast<size_t>(r)].width() > s[static_cast<size_t>(widest)].width()) widest = r;
  }
  Range& w = s[static_cast<size_t>(widest)];
  const int mid = w.lo + (w.hi - w.lo) / 2;
  Starts low = s, high = s;
  low[static_cast<size_t>(widest)].hi = mid;
  high[static_cast<size_t>(widest)].lo = mid + 1;
  return SearchCubes(search, low, L, found, seeds) || SearchCubes(search, high, L, found, seeds);
}

// Searches every start triple for a passing cube of side L; blocks of
// half the side keep each node's core at least half a cube.
bool ForEachStartBlock(Search& search, int L, std::array<int, 3>* found, std::vector<Starts>* seeds) {
  const int n = search.n();
  const int w = std::max(1, L / 2);
  for (int a = 0; a < n; a += w) {
    for (int b = a; b < n; b += w) {
      for (int c = b; c < n; c += w) {
        const Starts s = {Range{a, std::min(a + w, n) - 1}, Range{b, std::min(b + w, n) - 1},
                          Range{c, std::min(c + w, n) - 1}};
        if (SearchCubes(search, s, L, found, seeds)) return true;
        if (search.exhausted()) return false;
      }
    }
  }
  return false;
}

// ---- Phase 2: boxes with every side >= L, best total first. ----

struct BoxNode {
  std::array<Range, 3> start;
  std::array<Range, 3> end;
  int bound = 0;  // upper bound on the total of any member
  bool operator<(const BoxNode& o) const { return bound < o.bound; }
};

bool PropagateBox(BoxNode& b, int L, int n) {
  auto& s = b.start;
  auto& e = b.end;
  for (int round = 0; round < 16; ++round) {
    const BoxNode old = b;
    for (size_t r = 0; r < 3; ++r) {
      e[r].lo = std::max(e[r].lo, s[r].lo + L - 1);
      s[r].hi = std::min(s[r].hi, e[r].hi - L + 1);
    }
    s[0].lo = std::max({s[0].lo, 0, e[2].lo + 1 - n});
    s[1].lo = std::max(s[1].lo, e[0].lo + 1);
    s[2].lo = std::max(s[2].lo, e[1].lo + 1);
    s[2].hi = std::min(s[2].hi, n - 1);
    e[0].hi = std::min(e[0].hi, s[1].hi - 1);
    e[1].hi = std::min(e[1].hi, s[2].hi - 1);
    e[2].hi = std::min(e[2].hi, s[0].hi + n - 1);
    for (size_t r = 0; r < 3; ++r) {
      if (s[r].lo > s[r].hi || e[r].lo > e[r].hi) return false;
    }
    if (s == old.start && e == old.end) break;
  }
  b.bound = 0;
  for (size_t r = 0; r < 3; ++r) b.bound += e[r].hi - s[r].lo + 1;
  return true;
}

Grasp MakeGrasp(const Runs& r, bool verified) {
  Grasp g;
  g.I = r[0];
  g.J = r[1];
  g.K = r[2];
  g.min_region = std::min({r[0].count, r[1].count, r[2].count});
  g.verified = verified;
  g.checked_triples = verified ? static_cast<long long>(r[0].count) * r[1].count * r[2].count : 0;
  return g;
}

// The best box (total) among members of the seeds, every side >= L; starts
// from the incumbent cube (total 3 L).
Runs BestBox(Search& search, const std::vector<Starts>& seeds, int L, const Runs& incumbent) {
  const int n = search.n();
  Runs best = incumbent;
  int best_total = 3 * L;
  std::priority_queue<BoxNode> queue;
  for (const Starts& s : seeds) {
    BoxNode b;
    b.start = s;
    for (size_t r = 0; r < 3; ++r) b.end[r] = Range{s[r].lo + L - 1, s[r].hi + n - 1};
    if (PropagateBox(b, L, n)) queue.push(b);
  }
  while (!queue.empty() && !search.exhausted()) {
    BoxNode b = queue.top();
    queue.pop();
    if (b.bound <= best_total) break;  // best first: nothing left can beat it
    Runs core;
    for (size_t r = 0; r < 3; ++r) core[r] = RunOf(b.start[r].hi, b.end[r].lo, n);
    if (search.Excluded(core) || !search.AllPass(core)) continue;
    Runs whole;
    for (size_t r = 0; r < 3; ++r) whole[r] = RunOf(b.start[r].lo, b.end[r].hi, n);
    const bool canonical = b.end[0].hi < b.start[1].lo && b.end[1].hi < b.start[2].lo &&
                           b.end[2].hi < b.start[0].lo + n;
    if (canonical && !search.Excluded(whole) && search.AllPass(whole)) {
      best = whole;
      best_total = b.bound;
      continue;
    }
    // Split the widest of the six ranges.
    Range* widest = &b.start[0];
    for (size_t r = 0; r < 3; ++r) {
      if (b.start[r].width() > widest->width()) widest = &b.start[r];
      if (b.end[r].width() > widest->width()) widest = &b.end[r];
    }
    if (widest->width() == 1) continue;  // a single box, and it failed
    const Range saved = *widest;
    const int mid = saved.lo + (saved.hi - saved.lo) / 2;
    for (int half = 0; half < 2; ++half) {
      *widest = half == 0 ? Range{saved.lo, mid} : Range{mid + 1, saved.hi};
      BoxNode child = b;
      if (PropagateBox(child, L, n) && child.bound > best_total) queue.push(child);
    }
  }
  return best;
}

}  // namespace

bool RegionsOverlap(const Runs& a, const Runs& b, int n) {
  std::array<int, 3> p = {0, 1, 2};
  do {
    if (Intersects(a[0], b[static_cast<size_t>(p[0])], n) && Intersects(a[1], b[static_cast<size_t>(p[1])], n) &&
        Intersects(a[2], b[static_cast<size_t>(p[2])], n))
      return true;
  } while (std::next_permutation(p.begin(), p.end()));
  return false;
}

OptimalRegions FindOptimalRegions(const GraspPredicate& predicate, const OptimalRegionOptions& options) {
  if (options.max_grasps < 0) {
    throw InputError("grasps to return must be >= 0, got " + std::to_string(options.max_grasps));
  }
  OptimalRegions out;
  const int n = predicate.size();
  Search search(predicate, options.node_budget);
  int hi = n / 3;  // largest shortest region not yet refuted
  for (int g = 0; g < options.max_grasps && hi >= 1; ++g) {
    // Phase 1: binary search on the side L of a passing cube (feasibility
    // is monotone: a passing cube contains passing cubes of every smaller
    // side at its start corner).
    int lo = 0;
    std::array<int, 3> at{};
    while (lo < hi && !search.exhausted()) {
      const int L = lo + (hi - lo + 1) / 2;
      std::array<int, 3> found{};
      if (ForEachStartBlock(search, L, &found, nullptr)) {
        lo = L;
        at = found;
      } else if (!search.exhausted()) {
        hi = L - 1;
      }
    }
    if (g == 0) out.upper_bound = hi;
    if (search.exhausted()) out.budget_exhausted = true;
    if (lo == 0) break;
    Runs best = CubeRuns(at[0], at[1], at[2], lo, n);
    // Phase 2: the largest total over boxes of shortest side lo, seeded by
    // every start range whose cubes all pass.
    if (!search.exhausted()) {
      std::vector<Starts> seeds;
      ForEachStartBlock(search, lo, nullptr, &seeds);
      best = BestBox(search, seeds, lo, best);
      if (search.exhausted()) out.budget_exhausted = true;
    }
    const bool exhausted = search.exhausted();
    out.grasps.push_back(MakeGrasp(best, search.Certify(best)));
    if (exhausted) break;  // the budget is spent: no search for more grasps
    search.Exclude(best);
    hi = lo;  // later grasps are no better
  }
  out.nodes = search.nodes();
  out.decisions = search.decisions();
  return out;
}

}  // namespace trigrasp
