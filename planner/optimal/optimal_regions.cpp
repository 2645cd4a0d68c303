#include "trigrasp/planner/optimal_regions.hpp"

#include "trigrasp/planner/flat_map.hpp"
#include "trigrasp/planner/region_oracle.hpp"
#include "trigrasp/support/parallel.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <queue>
#include <string>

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

CyclicInterval RunOf(int begin, int end, int n) { return CyclicInterval{((begin % n) + n) % n, end - begin + 1}; }

bool Intersects(const CyclicInterval& a, const CyclicInterval& b, int n) {
  if (a.count == 0 || b.count == 0) return false;
  return a.contains(b.first, n) || b.contains(a.first, n);
}

// The enclosures of the predicate's samples, built once and shared by
// every search: the plain evaluator's, and the framed one's for a margin.
struct SampleTrees {
  explicit SampleTrees(const GraspPredicate& pred) : plain(EnclosureTree::OfSamples(pred.plain())) {
    if (!pred.shifts().empty()) framed.emplace(EnclosureTree::OfSamples(pred.framed()));
  }
  EnclosureTree plain;
  std::optional<EnclosureTree> framed;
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
  BlockCertifier(const GraspPredicate& pred, const SampleTrees& trees, long long budget)
      : pred_(pred), n_(pred.size()), budget_(budget), trees_(trees) {}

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
  using Key = std::array<std::uint32_t, 3>;

  bool Decide(Block a, Block b, Block c) {
    // The predicate is symmetric: one entry per unordered block triple.
    if (a.Key() > b.Key()) std::swap(a, b);
    if (b.Key() > c.Key()) std::swap(b, c);
    if (a.Key() > b.Key()) std::swap(a, b);
    const int volume_log2 = a.log2 + b.log2 + c.log2;
    if (volume_log2 <= 3) {
      for (int x = 0; x < (1 << a.log2); ++x) {
        for (int y = 0; y < (1 << b.log2); ++y) {
          for (int z = 0; z < (1 << c.log2); ++z)
            if (!pred_((a.first + x) % n_, (b.first + y) % n_, (c.first + z) % n_)) return false;
        }
      }
      return true;
    }
    const Key key = {a.Key(), b.Key(), c.Key()};
    if (const bool* known = memo_.Find(key)) return *known;
    if (budget_ > 0 && decisions_ >= budget_) {
      exhausted_ = true;
      return false;  // not memoised: unknown, not failed
    }
    ++decisions_;
    bool result = false;
    switch (Bound(a, b, c)) {
      case BoxVerdict::kAllPass: result = true; break;
      case BoxVerdict::kNonePass: result = false; break;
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
    *memo_.TryEmplace(key).first = result;
    return result;
  }

  // All evaluators of the predicate: every one must pass every triple.
  BoxVerdict Bound(const Block& a, const Block& b, const Block& c) const {
    auto run = [&](const EnclosureTree& t, const Block& x) { return t.Run(x.first, 1 << x.log2); };
    bool unsure = false;
    const EnclosureTree& plain_tree = trees_.plain;
    const BoxVerdict plain = BoundTriple(run(plain_tree, a), run(plain_tree, b), run(plain_tree, c));
    if (plain == BoxVerdict::kNonePass) return plain;
    unsure |= plain == BoxVerdict::kUnsure;
    if (trees_.framed) {
      const EnclosureTree& t = *trees_.framed;
      const WrenchEnclosure ea = run(t, a), eb = run(t, b), ec = run(t, c);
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
  const SampleTrees& trees_;
  FlatMap<Key, bool> memo_{16};  // verdicts of decided block triples
};

// ---- The atom grid: a coarse map of the contact space. ----

// Atoms are runs of b consecutive samples (the last one shorter), m =
// ceil(n / b) <= max_atoms of them. Each triple of atoms (a repeated atom
// included) is classified once by the interval bounds of its samples'
// enclosures, under every evaluator of the predicate: every triple passes,
// none does, or unsure. With b = 1 the unsure triples of three samples are
// decided by the exact test, so the grid is the force-closure space itself.
// Prefix sums over the classes answer, for a box of sample runs, "some
// atom triple wholly inside fails" and "every atom triple it meets
// passes" in O(1), and the grid's own optimum (the brute force of
// region_oracle.hpp over atoms) gives a certified incumbent and an upper
// bound on the optimum.
class AtomGrid {
 public:
  enum Class : std::uint8_t { kPass, kFail, kUnsure };

  AtomGrid(const GraspPredicate& pred, const SampleTrees& trees, int max_atoms)
      : n_(pred.size()), b_((n_ + max_atoms - 1) / max_atoms), m_((n_ + b_ - 1) / b_),
        class_(static_cast<size_t>(m_) * m_ * m_, kUnsure) {
    std::vector<WrenchEnclosure> plain(static_cast<size_t>(m_));
    std::vector<std::vector<WrenchEnclosure>> shifted(pred.shifts().size(), plain);
    for (int a = 0; a < m_; ++a) {
      const int lo = a * b_, hi = std::min(n_, lo + b_);
      plain[static_cast<size_t>(a)] = trees.plain.Range(lo, hi);
      if (pred.shifts().empty()) continue;
      const WrenchEnclosure f = trees.framed->Range(lo, hi);
      for (size_t v = 0; v < pred.shifts().size(); ++v)
        shifted[v][static_cast<size_t>(a)] = ShiftEnclosure(f, pred.shifts()[v]);
    }
    auto classify = [&](int a, int b, int c) {
      auto bound = [&](const std::vector<WrenchEnclosure>& e) {
        return BoundTriple(e[static_cast<size_t>(a)], e[static_cast<size_t>(b)], e[static_cast<size_t>(c)]);
      };
      BoxVerdict v = bound(plain);
      for (size_t s = 0; s < shifted.size() && v != BoxVerdict::kNonePass; ++s) {
        const BoxVerdict w = bound(shifted[s]);
        if (w != BoxVerdict::kAllPass) v = w;
      }
      if (v == BoxVerdict::kAllPass) return kPass;
      if (v == BoxVerdict::kNonePass) return kFail;
      if (b_ == 1 && a != b && b != c) return pred(a, b, c) ? kPass : kFail;
      return kUnsure;
    };
    for (int a = 0; a < m_; ++a) {
      for (int b = a; b < m_; ++b) {
        for (int c = b; c < m_; ++c) {
          const Class k = classify(a, b, c);
          for (const auto& [x, y, z] : {std::array{a, b, c}, std::array{a, c, b}, std::array{b, a, c},
                                        std::array{b, c, a}, std::array{c, a, b}, std::array{c, b, a}})
            class_[Index(x, y, z)] = k;
        }
      }
    }
    fail_.emplace(m_, [&](int a, int b, int c) { return At(a, b, c) == kFail; });
    not_pass_.emplace(
        m_, [&](int a, int b, int c) { return At(a, b, c) != kPass; }, true);
  }

  int atoms() const { return m_; }
  int atom_size() const { return b_; }
  Class At(int a, int b, int c) const { return class_[Index(a, b, c)]; }

  // The samples of atoms first .. first + count - 1 (mod m), 1 <= count <= m.
  CyclicInterval Samples(int first, int count) const {
    const int last = first + count - 1;  // unrolled atom
    const int begin = first * b_;
    const int end = (last / m_) * n_ + std::min(n_, (last % m_ + 1) * b_);  // unrolled, exclusive
    return CyclicInterval{begin, end - begin};
  }

  // Some atom triple wholly inside the box's runs fails, so the box does.
  bool Refutes(const Runs& r) const {
    const CyclicInterval a = Inside(r[0]), b = Inside(r[1]), c = Inside(r[2]);
    return a.count > 0 && b.count > 0 && c.count > 0 && fail_->Count(a, b, c) > 0;
  }
  // Every atom triple the box's runs meet passes, so the box does.
  bool Proves(const Runs& r) const { return not_pass_->Count(Touching(r[0]), Touching(r[1]), Touching(r[2])) == 0; }

 private:
  size_t Index(int a, int b, int c) const {
    return (static_cast<size_t>(a) * static_cast<size_t>(m_) + static_cast<size_t>(b)) * static_cast<size_t>(m_) +
           static_cast<size_t>(c);
  }
  // Unrolled atom of an unrolled sample, and the first unrolled sample of an unrolled atom.
  int AtomOf(int t) const { return (t / n_) * m_ + (t % n_) / b_; }
  int StartOf(int a) const { return (a / m_) * n_ + (a % m_) * b_; }
  CyclicInterval Inside(const CyclicInterval& run) const {
    const int first = run.first, last = run.first + run.count - 1;
    int a0 = AtomOf(first), a1 = AtomOf(last);
    if (StartOf(a0) != first) ++a0;
    if (StartOf(a1 + 1) - 1 != last) --a1;
    return CyclicInterval{((a0 % m_) + m_) % m_, std::max(0, std::min(m_, a1 - a0 + 1))};
  }
  CyclicInterval Touching(const CyclicInterval& run) const {
    const int a0 = AtomOf(run.first), a1 = AtomOf(run.first + run.count - 1);
    return CyclicInterval{a0 % m_, std::min(m_, a1 - a0 + 1)};
  }

  int n_, b_, m_;
  std::vector<Class> class_;
  std::optional<TripleCounts> fail_;
  std::optional<TripleCounts> not_pass_;
};

// ---- The exact sample cube: the whole force-closure space, for the exact search. ----

// Which triples of samples pass, as bitsets: row (i, j), i <= j, holds bit
// k when (i, j, k) passes (the predicate is symmetric, so one row serves
// both orders of a pair). Built from the atom grid: a passing atom triple
// sets its samples' bits wholesale, a failing one leaves them clear, and
// only the sample triples of unsure atom triples are decided one by one,
// by the exact test. "Does every triple of the box pass?" is then |I| |J|
// masked comparisons of K's words: the block certifier's answer without
// its memory or budget. n^2 ceil(n / 64) words (2 MB at 256 samples, 16 MB
// at 512), so only up to kCubeMaxPoints.
constexpr int kCubeMaxPoints = 1024;

class SampleCube {
 public:
  // threads: workers filling the cube (it is the same for every count).
  SampleCube(const GraspPredicate& pred, const AtomGrid& grid, int threads)
      : n_(pred.size()), words_((n_ + 63) / 64),
        bits_(static_cast<size_t>(n_) * static_cast<size_t>(n_) * static_cast<size_t>(words_), 0) {
    const int m = grid.atoms();
    auto span = [&](int a) {  // the samples of atom a, [first, end)
      const CyclicInterval s = grid.Samples(a, 1);
      return std::array<int, 2>{s.first, s.first + s.count};
    };
    // One item per first atom x, over the atom triples x <= y <= z; the
    // workers set bits of shared rows, by atomic or (the result is the same
    // in any order).
    ParallelFor(m, threads, [&](long long x_item, int) {
      const int x = static_cast<int>(x_item);
      for (int y = x; y < m; ++y) {
        for (int z = y; z < m; ++z) {
          const AtomGrid::Class k = grid.At(x, y, z);
          if (k == AtomGrid::kFail) continue;
          const auto sx = span(x), sy = span(y), sz = span(z);
          if (k == AtomGrid::kPass) {
            SetBlocks(sx, sy, sz);
            continue;
          }
          // Each unordered triple i <= j <= l once (atoms are runs in
          // sample order), by the exact test. Triples with a repeated
          // sample are held too: the search asks about boxes whose runs
          // overlap (the union of a node's cubes), and the answer is the
          // exact test's on every triple of them, as the block
          // certifier's is.
          for (int i = sx[0]; i < sx[1]; ++i) {
            for (int j = std::max(sy[0], i); j < sy[1]; ++j) {
              for (int l = std::max(sz[0], j); l < sz[1]; ++l) {
                if (pred(i, j, l)) Set(i, j, l);
              }
            }
          }
        }
      }
    });
  }

  // Whether every triple of the box passes.
  bool AllPass(const Runs& r) const {
    // The longest run as the bits, the other two as the rows.
    size_t k = 0;
    for (size_t f = 1; f < 3; ++f) {
      if (r[f].count > r[k].count) k = f;
    }
    const CyclicInterval& a = r[(k + 1) % 3];
    const CyclicInterval& b = r[(k + 2) % 3];
    const int first = r[k].first, end = r[k].first + r[k].count;
    for (int x = 0; x < a.count; ++x) {
      for (int y = 0; y < b.count; ++y) {
        const std::uint64_t* row = Row(a.at(x, n_), b.at(y, n_));
        if (!AllSet(row, first, std::min(end, n_)) || (end > n_ && !AllSet(row, 0, end - n_))) return false;
      }
    }
    return true;
  }

 private:
  // Row (i, j) and row (j, i) are one: the row of the pair in order.
  size_t RowStart(int i, int j) const {
    if (i > j) std::swap(i, j);
    return (static_cast<size_t>(i) * static_cast<size_t>(n_) + static_cast<size_t>(j)) * static_cast<size_t>(words_);
  }
  std::uint64_t* Row(int i, int j) { return &bits_[RowStart(i, j)]; }
  const std::uint64_t* Row(int i, int j) const { return &bits_[RowStart(i, j)]; }
  // The words of bits lo .. hi - 1: f(word, mask of those bits in it), while f is true.
  template <class F>
  static bool ForEachWord(int lo, int hi, F&& f) {
    for (int w = lo / 64; lo < hi; ++w) {
      const int top = std::min(hi, (w + 1) * 64);
      const int width = top - lo;
      const std::uint64_t ones = width == 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << width) - 1);
      if (!f(w, ones << (lo % 64))) return false;
      lo = top;
    }
    return true;
  }
  static void Or(std::uint64_t& word, std::uint64_t mask) {
    std::atomic_ref<std::uint64_t>(word).fetch_or(mask, std::memory_order_relaxed);
  }
  static bool AllSet(const std::uint64_t* row, int lo, int hi) {
    return ForEachWord(lo, hi, [&](int w, std::uint64_t mask) { return (row[w] & mask) == mask; });
  }
  // Triple i <= j <= l passes.
  void Set(int i, int j, int l) {
    Or(Row(i, j)[l / 64], std::uint64_t{1} << (l % 64));
    Or(Row(i, l)[j / 64], std::uint64_t{1} << (j % 64));
    Or(Row(j, l)[i / 64], std::uint64_t{1} << (i % 64));
  }
  // Every triple of samples of [x0, x1) x [y0, y1) x [z0, z1) passes; the
  // ranges are atoms in sample order (equal, or disjoint and ascending).
  void SetBlocks(const std::array<int, 2>& x, const std::array<int, 2>& y, const std::array<int, 2>& z) {
    auto fill = [&](const std::array<int, 2>& p, const std::array<int, 2>& q, const std::array<int, 2>& r) {
      for (int i = p[0]; i < p[1]; ++i) {
        for (int j = std::max(q[0], i); j < q[1]; ++j) {
          std::uint64_t* row = Row(i, j);
          ForEachWord(r[0], r[1], [&](int w, std::uint64_t mask) { return (Or(row[w], mask), true); });
        }
      }
    };
    fill(x, y, z), fill(x, z, y), fill(y, z, x);
  }

  int n_, words_;
  std::vector<std::uint64_t> bits_;  // n * n rows of words_ words; row (i, j) used for i <= j
};

// A search: the predicate, its own budget and memory of decided block
// triples (its certifier), the grid, and the grasps found before.
class Search {
 public:
  Search(const GraspPredicate& pred, const SampleTrees& trees, long long budget)
      : pred_(pred), n_(pred.size()), certifier_(pred, trees, budget) {}

  int n() const { return n_; }
  long long nodes() const { return nodes_; }
  long long decisions() const { return certifier_.decisions(); }
  bool exhausted() const { return certifier_.exhausted(); }
  void Exclude(const Runs& r) { excluded_.push_back(r); }
  void UseGrid(const AtomGrid* grid) { grid_ = grid; }
  // The whole cube, when computed: it answers every box exactly, and the
  // block certifier (and so the budget) is not asked.
  void UseCube(const SampleCube* cube) { cube_ = cube; }

  // Whether every member of a node would share a triple with an earlier
  // grasp (its core does), or whether one box does.
  bool Excluded(const Runs& r) const {
    return std::any_of(excluded_.begin(), excluded_.end(), [&](const Runs& e) { return RegionsOverlap(r, e, n_); });
  }

  // Whether every triple of the box passes: the grid's classes first, then
  // the cube when there is one; else a few single triples (most failing
  // boxes fail at a corner or the centre), then the exact certificate.
  // Counts one node per call; false once the budget is spent.
  bool AllPass(const Runs& r) {
    if (exhausted()) return false;
    ++nodes_;
    if (grid_) {
      if (grid_->Refutes(r)) return false;
      if (grid_->Proves(r)) return true;
    }
    if (cube_) return cube_->AllPass(r);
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
  bool Certify(const Runs& r) { return cube_ ? cube_->AllPass(r) : certifier_.AllPassUnlimited(r); }

 private:
  const GraspPredicate& pred_;
  int n_;
  long long nodes_ = 0;
  BlockCertifier certifier_;
  std::vector<Runs> excluded_;
  const AtomGrid* grid_ = nullptr;
  const SampleCube* cube_ = nullptr;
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

IndependentRegions MakeGrasp(const Runs& r, bool verified) {
  IndependentRegions g;
  g.I = r[0];
  g.J = r[1];
  g.K = r[2];
  g.min_region = std::min({r[0].count, r[1].count, r[2].count});
  g.verified = verified;
  g.checked_triples = verified ? static_cast<long long>(r[0].count) * r[1].count * r[2].count : 0;
  return g;
}

// The best box (total) among members of the seeds, every side >= L; starts
// from the incumbent (every side >= L).
Runs BestBox(Search& search, const std::vector<Starts>& seeds, int L, const Runs& incumbent) {
  const int n = search.n();
  Runs best = incumbent;
  int best_total = incumbent[0].count + incumbent[1].count + incumbent[2].count;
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
    const bool canonical =
        b.end[0].hi < b.start[1].lo && b.end[1].hi < b.start[2].lo && b.end[2].hi < b.start[0].lo + n;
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

int Shortest(const Runs& r) { return std::min({r[0].count, r[1].count, r[2].count}); }

// The grid's best box of passing atom triples that shares no triple with an
// earlier grasp, as sample runs ordered by their first sample; nullopt when
// no atom triple passes.
std::optional<Runs> GridBox(const AtomGrid& grid, const std::vector<Runs>& excluded, int n) {
  const int m = grid.atoms();
  const RegionOptimum o = BruteForceOptimalRegions(m, [&](int a, int b, int c) {
    if (grid.At(a, b, c) != AtomGrid::kPass) return false;
    const Runs cell = {grid.Samples(a, 1), grid.Samples(b, 1), grid.Samples(c, 1)};
    return std::none_of(excluded.begin(), excluded.end(), [&](const Runs& e) { return RegionsOverlap(cell, e, n); });
  });
  if (o.min_region == 0) return std::nullopt;
  Runs r;
  for (size_t f = 0; f < 3; ++f) r[f] = grid.Samples(o.regions[f].first, o.regions[f].count);
  return r;
}

// An upper bound on the shortest region of any passing box of samples: a
// run of S samples holds at least floor((S - b + 1) / b) whole atoms, and the
// atom triples inside a passing box are not failing, so with A the grid's
// best shortest side over atom triples that do not fail, S <= (A + 2) b - 2.
int GridUpperBound(const AtomGrid& grid, int n) {
  const int b = grid.atom_size();
  const RegionOptimum o = BruteForceOptimalRegions(
      grid.atoms(), [&](int a, int bb, int c) { return grid.At(a, bb, c) != AtomGrid::kFail; });
  const int bound = b == 1 ? o.min_region : (o.min_region + 2) * b - 2;
  return std::min(bound, n / 3);
}

// Growth of a passing box of disjoint runs (in cyclic order) at the sample
// level: a run grows at its end (side 0) or start (side 1) by d samples
// when the slab of those samples against the other two runs passes and the
// grown box shares no triple with an earlier grasp. Every box it holds
// passes.
class Grower {
 public:
  Grower(Search& search, const Runs& r) : search_(search), n_(search.n()), r_(r) {}
  const Runs& box() const { return r_; }

  // Samples between run f's side and its neighbour there.
  int Room(size_t f, int side) const {
    const CyclicInterval& next = r_[(f + 1) % 3];
    const CyclicInterval& prev = r_[(f + 2) % 3];
    const int gap = side == 0 ? next.first - (r_[f].first + r_[f].count) : r_[f].first - (prev.first + prev.count);
    return (gap % n_ + n_) % n_;
  }
  // Grows run f by d at side when that passes.
  bool TryGrow(size_t f, int side, int d) {
    if (d < 1 || d > Room(f, side)) return false;
    CyclicInterval slab;
    const Runs grown = Grown(f, side, d, slab);
    Runs test = r_;
    test[f] = slab;
    if (search_.Excluded(grown) || !search_.AllPass(test)) return false;
    r_ = grown;
    return true;
  }
  // Grows run f at side as far as it passes (galloping, then bisection);
  // returns the samples added.
  int GrowMax(size_t f, int side) {
    const int room = Room(f, side);
    int added = 0;
    for (int d = 1; added < room && !search_.exhausted();) {
      d = std::min(d, room - added);
      if (TryGrow(f, side, d)) {
        added += d;
        d *= 2;
      } else if (d > 1) {
        d /= 2;
      } else {
        break;
      }
    }
    return added;
  }
  // The box in canonical order (by first sample).
  Runs Sorted() const {
    Runs r = r_;
    std::sort(r.begin(), r.end(), [](const CyclicInterval& a, const CyclicInterval& b) { return a.first < b.first; });
    return r;
  }

 private:
  Runs Grown(size_t f, int side, int d, CyclicInterval& slab) const {
    Runs grown = r_;
    if (side == 0) {
      slab = CyclicInterval{(r_[f].first + r_[f].count) % n_, d};
      grown[f].count += d;
    } else {
      slab = CyclicInterval{((r_[f].first - d) % n_ + n_) % n_, d};
      grown[f] = CyclicInterval{slab.first, r_[f].count + d};
    }
    return grown;
  }

  Search& search_;
  int n_;
  Runs r_;
};

// The incumbent from a passing box: with to_cube (a box of the grid) its
// runs cut to their middle parts of the shortest length (a cube, away from
// where the box meets failing triples), then grown shortest run first by steps of a
// quarter of its length, halved down to one sample where a step fails,
// until no run can grow; then each end as far as it passes (the total).
Runs GrowIncumbent(Search& search, Runs r, bool to_cube) {
  const int side = Shortest(r);
  for (CyclicInterval& run : r) {
    if (!to_cube) break;
    run.first = (run.first + (run.count - side) / 2) % search.n();
    run.count = side;
  }
  Grower grower(search, r);
  std::array<bool, 3> frozen{};
  while (!search.exhausted()) {
    size_t f = 3;
    for (size_t k = 0; k < 3; ++k) {
      if (!frozen[k] && (f == 3 || grower.box()[k].count < grower.box()[f].count)) f = k;
    }
    if (f == 3) break;
    bool grew = false;
    for (int d = std::max(1, grower.box()[f].count / 4); d >= 1 && !grew; d /= 2) {
      grew = grower.TryGrow(f, 0, d) || grower.TryGrow(f, 1, d);
    }
    frozen[f] = !grew;
  }
  for (int round = 0; round < 2 && !search.exhausted(); ++round) {
    int added = 0;
    for (size_t f = 0; f < 3; ++f) {
      for (int s = 0; s < 2; ++s) added += grower.GrowMax(f, s);
    }
    if (added == 0) break;
  }
  return grower.Sorted();
}

// A seed box (disjoint runs in cyclic order) shrunk about the middles of its
// runs by the least fraction that passes (bisection, 8 steps); nullopt when
// not even its middle samples pass or it shares a triple with an earlier
// grasp.
std::optional<Runs> ShrinkToPass(Search& search, const Runs& seed) {
  const int n = search.n();
  auto shrunk = [&](double lambda) {
    Runs r = seed;
    for (CyclicInterval& run : r) {
      const int keep = std::max(1, static_cast<int>(std::ceil((1.0 - lambda) * run.count)));
      run.first = (run.first + (run.count - keep) / 2) % n;
      run.count = keep;
    }
    return r;
  };
  auto passes = [&](const Runs& r) { return !search.Excluded(r) && search.AllPass(r); };
  if (passes(seed)) return seed;
  if (!passes(shrunk(1.0))) return std::nullopt;
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 8 && !search.exhausted(); ++it) {
    const double mid = 0.5 * (lo + hi);
    (passes(shrunk(mid)) ? hi : lo) = mid;
  }
  return shrunk(hi);
}

bool Better(const Runs& a, const Runs& b) {
  const int sa = Shortest(a), sb = Shortest(b);
  return sa != sb ? sa > sb : a[0].count + a[1].count + a[2].count > b[0].count + b[1].count + b[2].count;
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
  if (options.grid_atoms < 3) {
    throw InputError("atoms of the planner's grid must be >= 3, got " + std::to_string(options.grid_atoms));
  }
  ResolveThreads(options.threads);
  OptimalRegions out;
  const int n = predicate.size();
  const SampleTrees trees(predicate);
  const AtomGrid grid(predicate, trees, std::min(options.grid_atoms, n));
  // The exact search only where it is affordable; beyond, the grid's
  // incumbent grown at the sample level, with the grid's bound.
  const bool exact = n <= options.exact_max_points;
  // One search for the exact method; beyond it one per start box (the
  // grid's, then each seed), each with its own memory of decided block
  // triples (kept from grasp to grasp) and its own budget, so that the
  // start boxes grow on separate workers and the grasps do not depend on
  // how many there are.
  std::vector<std::unique_ptr<Search>> searches;
  std::optional<SampleCube> cube;
  if (exact && n <= kCubeMaxPoints && options.max_grasps > 0) cube.emplace(predicate, grid, options.threads);
  for (size_t k = 0; k < (exact ? 1 : 1 + options.seeds.size()); ++k) {
    searches.push_back(std::make_unique<Search>(predicate, trees, options.node_budget));
    searches.back()->UseGrid(&grid);
    if (cube) searches.back()->UseCube(&*cube);
  }
  Search& search = *searches[0];
  auto exhausted = [&] {
    return std::any_of(searches.begin(), searches.end(), [](const auto& s) { return s->exhausted(); });
  };
  int hi = options.max_grasps > 0 ? GridUpperBound(grid, n) : 0;  // largest shortest region not yet refuted
  out.upper_bound = hi;
  std::vector<Runs> excluded;
  for (int g = 0; g < options.max_grasps && hi >= 1; ++g) {
    // Each start box shrunk until it passes and grown at the sample level
    // (the grid's cut to a cube first); the best of them, the first on ties.
    std::vector<std::optional<Runs>> grown(searches.size());
    ParallelFor(static_cast<long long>(searches.size()), options.threads, [&](long long k, int) {
      Search& s = *searches[static_cast<size_t>(k)];
      if (k == 0) {
        if (const auto box = GridBox(grid, excluded, n)) grown[0] = GrowIncumbent(s, *box, true);
      } else if (const auto start = ShrinkToPass(s, options.seeds[static_cast<size_t>(k) - 1])) {
        grown[static_cast<size_t>(k)] = GrowIncumbent(s, *start, false);
      }
    });
    std::optional<Runs> best;
    for (const std::optional<Runs>& r : grown) {
      if (r && (!best || Better(*r, *best))) best = r;
    }
    int lo = best ? std::min(Shortest(*best), hi) : 0;
    if (exact && !search.exhausted()) {
      // Phase 1: the largest side L of a passing cube above the incumbent
      // (feasibility is monotone: a passing cube contains passing cubes of
      // every smaller side at its start corner). The incumbent is usually
      // within a few samples of the optimum, and refuting a side far above
      // it is wasted work, so L gallops up from the incumbent (lo + 1,
      // lo + 2, lo + 4, ...) until a side fails, then bisects.
      std::optional<std::array<int, 3>> at;
      int step = 1;
      bool bracketed = false;
      while (lo < hi && !search.exhausted()) {
        const int L = bracketed ? lo + (hi - lo + 1) / 2 : std::min(hi, lo + step);
        std::array<int, 3> found{};
        if (ForEachStartBlock(search, L, &found, nullptr)) {
          lo = L;
          at = found;
          step *= 2;
        } else if (!search.exhausted()) {
          hi = L - 1;
          bracketed = true;
        }
      }
      if (at) best = CubeRuns((*at)[0], (*at)[1], (*at)[2], lo, n);
      // Phase 2: the largest total over boxes of shortest side lo, seeded by
      // every start range whose cubes all pass.
      if (best && !search.exhausted()) {
        std::vector<Starts> seeds;
        ForEachStartBlock(search, lo, nullptr, &seeds);
        best = BestBox(search, seeds, lo, *best);
      }
    }
    if (g == 0) out.upper_bound = hi;
    if (exhausted()) out.budget_exhausted = true;
    if (!best) break;
    // Beyond the exact search every box the grid and the slabs proved is
    // certified by construction; re-proving it whole would cost the
    // resolution the slabs already paid for.
    out.grasps.push_back(MakeGrasp(*best, exact ? search.Certify(*best) : true));
    if (options.on_grasp) options.on_grasp(out.grasps.back());
    if (exhausted()) break;  // the budget is spent: no search for more grasps
    for (const auto& s : searches) s->Exclude(*best);
    excluded.push_back(*best);
    hi = exact ? Shortest(*best) : hi;  // later grasps are no better
  }
  for (const auto& s : searches) {
    out.nodes += s->nodes();
    out.decisions += s->decisions();
  }
  return out;
}

}  // namespace trigrasp
