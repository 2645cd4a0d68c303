// Tests of margin.hpp: the sample predicate with a Ferrari-Canny margin is
// sound (it passes only triples of quality >= Q) and complete up to the
// icosahedron's factor (every triple of quality >= Q / inradius passes),
// checked against FerrariCannyQuality on random triples.

#include "trigrasp/planner/margin.hpp"

#include "support/test_objects.hpp"
#include "trigrasp/planner/grasp_quality.hpp"
#include "trigrasp/planner/shapes.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace trigrasp {
namespace {

std::vector<Object> Objects() {
  return {MakeEllipse(40, 1, 3), testing::MakeWobblyStar(120, 3), MakeEllipse(90, 1.2, 1)};
}

std::array<int, 3> RandomTriple(std::mt19937_64& rng, int n) {
  std::uniform_int_distribution<int> sample(0, n - 1);
  std::array<int, 3> t{};
  do {
    t = {sample(rng), sample(rng), sample(rng)};
  } while (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]);
  return t;
}

Triple Contacts(const Object& o, const std::array<int, 3>& t) {
  return {SampleContact(o, t[0]), SampleContact(o, t[1]), SampleContact(o, t[2])};
}

TEST(Margin, SoundAndCompleteUpToTheInradiusOnRandomTriples) {
  std::mt19937_64 rng(20240611);
  long long passed = 0, above_bound = 0, in_gap = 0;
  for (const Object& o : Objects()) {
    const WrenchFrame frame = ObjectWrenchFrame(o);
    for (double mu : {0.3, 0.5, 1.0}) {
      for (double q : {0.01, 0.03, 0.08}) {
        SCOPED_TRACE(::testing::Message() << o.name << " N = " << o.size() << " mu = " << mu << " Q = " << q);
        const GraspPredicate pred(o, mu, q);
        EXPECT_EQ(pred.size(), o.size());
        EXPECT_EQ(pred.mu(), mu);
        EXPECT_EQ(pred.min_quality(), q);
        for (int draw = 0; draw < 1500; ++draw) {
          const auto t = RandomTriple(rng, o.size());
          const bool pass = pred(t[0], t[1], t[2]);
          const double quality = FerrariCannyQuality(Contacts(o, t), mu, frame);
          // Sound: a passing triple has the margin.
          if (pass) {
            EXPECT_GE(quality, q - 1e-12) << t[0] << "," << t[1] << "," << t[2];
          }
          // Complete up to the factor: the ball of radius Q / inradius
          // contains the icosahedron. The 1e-12 keeps an exact tie (probability
          // zero here) from deciding the test.
          if (quality >= q / kIcosahedronInradius + 1e-12) {
            EXPECT_TRUE(pass) << t[0] << "," << t[1] << "," << t[2] << " quality " << quality;
          }
          passed += pass;
          above_bound += quality >= q / kIcosahedronInradius;
          in_gap += quality >= q && quality < q / kIcosahedronInradius;
        }
      }
    }
  }
  // Both implications were exercised, and triples near the margin too.
  EXPECT_GT(passed, 1000);
  EXPECT_GT(above_bound, 1000);
  EXPECT_GT(in_gap, 50);
}

TEST(Margin, WithoutAMarginItIsTheExactTest) {
  std::mt19937_64 rng(7);
  for (const Object& o : Objects()) {
    for (double mu : {0.2, 0.6}) {
      const GraspPredicate pred(o, mu);
      const FcEvaluator fc(o, mu);
      int agree = 0;
      for (int draw = 0; draw < 2000; ++draw) {
        const auto t = RandomTriple(rng, o.size());
        agree += pred(t[0], t[1], t[2]) == fc(t[0], t[1], t[2]);
      }
      EXPECT_EQ(agree, 2000) << o.name << " mu = " << mu;
    }
  }
}

TEST(Margin, SymmetricInItsArguments) {
  std::mt19937_64 rng(11);
  const Object o = testing::MakeWobblyStar(120, 3);
  const GraspPredicate pred(o, 0.5, 0.03);
  for (int draw = 0; draw < 1000; ++draw) {
    const auto [i, j, k] = RandomTriple(rng, o.size());
    const bool v = pred(i, j, k);
    EXPECT_EQ(pred(i, k, j), v);
    EXPECT_EQ(pred(j, i, k), v);
    EXPECT_EQ(pred(j, k, i), v);
    EXPECT_EQ(pred(k, i, j), v);
    EXPECT_EQ(pred(k, j, i), v);
  }
}

// Certify is exact: it proves a box exactly when every triple passes.
TEST(Margin, CertifyAgreesWithEveryTriple) {
  std::mt19937_64 rng(5);
  const Object o = MakeEllipse(60, 1, 2);
  const int n = o.size();
  int proven = 0, refuted = 0;
  for (double q : {0.0, 0.02, 0.05}) {
    const GraspPredicate pred(o, 0.6, q);
    std::uniform_int_distribution<int> first(0, n - 1), count(1, 7), gap(8, 25);
    for (int draw = 0; draw < 300; ++draw) {
      // Three disjoint runs at random places (runs of at most 7, starts at
      // least 8 apart and at most 50 past the first one).
      const int a = first(rng), b = a + gap(rng), c = b + gap(rng);
      const CyclicInterval I{a, count(rng)}, J{Wrap(b, n), count(rng)}, K{Wrap(c, n), count(rng)};
      bool all = true;
      for (int x = 0; x < I.count && all; ++x) {
        for (int y = 0; y < J.count && all; ++y)
          for (int z = 0; z < K.count && all; ++z) all = pred(I.at(x, n), J.at(y, n), K.at(z, n));
      }
      EXPECT_EQ(pred.Certify(I, J, K).all_force_closure, all)
          << "Q = " << q << " " << FormatInterval(I, n) << FormatInterval(J, n) << FormatInterval(K, n);
      proven += all;
      refuted += !all;
    }
  }
  EXPECT_GT(proven, 50);
  EXPECT_GT(refuted, 50);
}

TEST(Margin, InvariantUnderRotationShiftAndReversal) {
  // The margin's polytope P_Q turns with the object's frame, so a moved
  // object passes the same triples (it was fixed in world axes before, and
  // a turned object passed other triples near the boundary).
  const Object o = testing::MakeWobblyStar(48, 9);
  const int n = o.size();
  const double mu = 0.5, q = 0.03;
  const GraspPredicate base(o, mu, q);
  const Object turned = testing::Transformed(o, 0.9, 1.7, {-2.0, 5.0});
  const GraspPredicate pt(turned, mu, q);
  const int shift = 13;
  const GraspPredicate ps(testing::Shifted(o, shift), mu, q);
  const GraspPredicate pr(testing::Reversed(o), mu, q);
  int passing = 0, triples = 0;
  for (int i = 0; i < n; i += 2) {
    for (int j = i + 1; j < n; j += 2) {
      for (int k = j + 1; k < n; k += 3) {
        const bool b = base(i, j, k);
        passing += b;
        ++triples;
        EXPECT_EQ(pt(i, j, k), b) << i << " " << j << " " << k;
        EXPECT_EQ(ps(Wrap(i - shift, n), Wrap(j - shift, n), Wrap(k - shift, n)), b) << i << " " << j << " " << k;
        EXPECT_EQ(pr(n - 1 - i, n - 1 - j, n - 1 - k), b) << i << " " << j << " " << k;
      }
    }
  }
  EXPECT_GT(passing, 0);
  EXPECT_LT(passing, triples);
}

TEST(Margin, RejectsBadArguments) {
  const Object o = MakeEllipse(40, 1, 3);
  EXPECT_THROW(GraspPredicate(o, 0.0), InputError);
  EXPECT_THROW(GraspPredicate(o, 0.5, -0.01), InputError);
  EXPECT_THROW(GraspPredicate(o, 0.5, std::numeric_limits<double>::quiet_NaN()), InputError);
  EXPECT_THROW(GraspPredicate(o, 0.5, std::numeric_limits<double>::infinity()), InputError);
}

}  // namespace
}  // namespace trigrasp
