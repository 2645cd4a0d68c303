// Tests of generators.hpp: the committed scenario objects are exactly what
// their generators make, valid, concave where claimed, with exact normals.

#include "trigrasp/planner/generators.hpp"

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/shapes.hpp"

#include "support/files.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>

namespace trigrasp {
namespace {

using trigrasp::testing::Slurp;

const std::string kObjects = std::string(TRIGRASP_SOURCE_DIR) + "/scenarios/objects/";

TEST(ScenarioObjects, CommittedFilesAreByteIdenticalToTheGenerators) {
  const auto objects = MakeScenarioObjects();
  ASSERT_GE(objects.size(), 4u);
  for (const auto& s : objects) {
    SCOPED_TRACE(s.file);
    const std::string path = kObjects + s.file;
    ASSERT_TRUE(std::filesystem::exists(path)) << "run trigrasp generate-objects";
    EXPECT_EQ(Slurp(path), FormatObjectCsv(s.object, s.comment)) << "regenerate with trigrasp generate-objects";
  }
}

TEST(ScenarioObjects, Ellipse40IsTheExampleOneObject) {
  const auto objects = MakeScenarioObjects();
  ASSERT_EQ(objects[0].file, "ellipse40.csv");
  const Object e = MakeEllipse(40, 1.0, 3.0);
  EXPECT_EQ(FormatObjectCsv(objects[0].object), FormatObjectCsv(e));
  EXPECT_EQ(objects[0].object.points[0], Eigen::Vector2d(1.0, 0.0));
}

TEST(ScenarioObjects, IrregularObjectsAsTheIssueAsks) {
  int irregular = 0, concave = 0, has223 = 0;
  for (const auto& s : MakeScenarioObjects()) {
    SCOPED_TRACE(s.file);
    // Each committed file reads back (MakeObject validates it) to the same object.
    const Object o = ReadObjectCsv(kObjects + s.file);
    ASSERT_EQ(o.size(), s.object.size());
    EXPECT_TRUE(o.counter_clockwise);
    for (int i = 0; i < o.size(); ++i) {
      EXPECT_EQ(o.points[static_cast<size_t>(i)], s.object.points[static_cast<size_t>(i)]);
      EXPECT_EQ(o.theta[static_cast<size_t>(i)], s.object.theta[static_cast<size_t>(i)]);
    }
    const int reflex = CountReflexVertices(o.points);
    EXPECT_EQ(reflex > 0, s.concave) << reflex << " reflex vertices";
    if (s.file == "ellipse40.csv") continue;
    ++irregular;
    EXPECT_GE(o.size(), 150);
    EXPECT_LE(o.size(), 400);
    concave += s.concave;
    has223 += o.size() == 223 && s.concave;
    // The comment names the generator, its parameters and the seed.
    EXPECT_TRUE(std::regex_search(s.comment, std::regex("Generator: SampleFourierCurve\\(\\w+\\(.*\\), n=[0-9]+\\)")));
    if (s.comment.find("Random") != std::string::npos) {
      EXPECT_TRUE(std::regex_search(s.comment, std::regex("seed=[0-9]+")));
    }
  }
  EXPECT_GE(irregular, 3);
  EXPECT_GE(concave, 2);
  EXPECT_EQ(has223, 1);
}

// Normals: unit, perpendicular to the central-difference chord (within the
// angle the chord can deviate from the tangent on these smooth curves), and
// inward: a short step along the normal enters the polygon.
bool Inside(const std::vector<Eigen::Vector2d>& p, const Eigen::Vector2d& q) {
  bool in = false;
  for (size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
    if ((p[i].y() > q.y()) != (p[j].y() > q.y()) &&
        q.x() < (p[j].x() - p[i].x()) * (q.y() - p[i].y()) / (p[j].y() - p[i].y()) + p[i].x()) {
      in = !in;
    }
  }
  return in;
}

TEST(ScenarioObjects, NormalsArePerpendicularToTheChordAndPointInward) {
  for (const auto& s : MakeScenarioObjects()) {
    SCOPED_TRACE(s.file);
    const Object& o = s.object;
    const int n = o.size();
    const double spacing = Perimeter(o.points) / n;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d nrm = o.normal(i);
      EXPECT_NEAR(nrm.norm(), 1.0, 1e-12);
      const Eigen::Vector2d chord =
          (o.points[static_cast<size_t>((i + 1) % n)] - o.points[static_cast<size_t>((i + n - 1) % n)]).normalized();
      EXPECT_LT(std::abs(nrm.dot(chord)), 0.1) << "sample " << i + 1;
      EXPECT_TRUE(Inside(o.points, o.points[static_cast<size_t>(i)] + 0.25 * spacing * nrm)) << "sample " << i + 1;
      EXPECT_FALSE(Inside(o.points, o.points[static_cast<size_t>(i)] - 0.25 * spacing * nrm)) << "sample " << i + 1;
    }
  }
}

TEST(FourierCurve, SamplesAreEquallySpacedInArcLengthWithAnalyticNormals) {
  const FourierCurve c = RandomFourierCurve(7, 5, 0.4, 1.5);
  const int n = 300;
  const Object o = SampleFourierCurve(c, n, "blob");
  const double length = CurveLength(c);
  // Chords are a little shorter than the arcs they span, all nearly equal.
  for (int i = 0; i < n; ++i) {
    const double chord = (o.points[static_cast<size_t>((i + 1) % n)] - o.points[static_cast<size_t>(i)]).norm();
    EXPECT_LT(chord, length / n * (1 + 1e-9));
    EXPECT_GT(chord, length / n * 0.99);
  }
  // The normal is the left normal of the analytic tangent: check against a
  // finite difference of the curve at the sample's parameter (the polar angle
  // of a star-shaped curve with sx = 1 is atan2(y / sy, x)).
  for (int i = 0; i < n; i += 17) {
    const Eigen::Vector2d p = o.points[static_cast<size_t>(i)];
    const double t = std::atan2(p.y() / c.sy, p.x() / c.sx);
    EXPECT_NEAR((CurvePoint(c, t) - p).norm(), 0.0, 1e-9);
    const double h = 1e-6;
    const Eigen::Vector2d d = (CurvePoint(c, t + h) - CurvePoint(c, t - h)) / (2 * h);
    EXPECT_NEAR(o.theta[static_cast<size_t>(i)], std::atan2(d.x(), -d.y()), 1e-7);
  }
  // The curve's length converges: a fine polygon is just shorter.
  const Object fine = SampleFourierCurve(c, 4000, "fine");
  EXPECT_NEAR(Perimeter(fine.points), length, 1e-5 * length);
  EXPECT_LT(Perimeter(fine.points), length);
}

TEST(FourierCurve, SameSeedSameBitsDifferentSeedDifferentCurve) {
  const Object a = SampleFourierCurve(RandomFourierCurve(42, 6, 0.45, 1.6), 100, "a");
  const Object b = SampleFourierCurve(RandomFourierCurve(42, 6, 0.45, 1.6), 100, "a");
  const Object c = SampleFourierCurve(RandomFourierCurve(43, 6, 0.45, 1.6), 100, "a");
  EXPECT_EQ(FormatObjectCsv(a), FormatObjectCsv(b));
  EXPECT_NE(FormatObjectCsv(a), FormatObjectCsv(c));
}

TEST(FourierCurve, ConcavityOfAStarFollowsItsDepth) {
  // r = 1 + d cos(k t) is convex exactly when d <= 1 / (k^2 - 1).
  EXPECT_EQ(CountReflexVertices(SampleFourierCurve(StarCurve(5, 0.03), 400, "s").points), 0);
  EXPECT_GT(CountReflexVertices(SampleFourierCurve(StarCurve(5, 0.06), 400, "s").points), 0);
}

TEST(FourierCurve, BadCurvesThrowNamingTheProblem) {
  FourierCurve c;
  c.harmonics = {{2, 0.6, 0.0}, {3, -0.5, 1.0}};
  EXPECT_THROW(
      {
        try {
          CheckFourierCurve(c);
        } catch (const InputError& e) {
          EXPECT_TRUE(std::regex_search(e.what(), std::regex("sum of \\|a_k\\| must be < 1.*1\\.1")));
          throw;
        }
      },
      InputError);
  EXPECT_THROW(SampleFourierCurve(c, 100, "x"), InputError);
  c.harmonics = {{0, 0.1, 0.0}};
  EXPECT_THROW(CheckFourierCurve(c), InputError);
  c.harmonics.clear();
  c.radius = -1;
  EXPECT_THROW(CheckFourierCurve(c), InputError);
  EXPECT_THROW(SampleFourierCurve(FourierCurve{}, 5, "x"), InputError);
  EXPECT_THROW(RandomFourierCurve(1, 1, 0.5, 1.0), InputError);
  EXPECT_THROW(RandomFourierCurve(1, 4, 1.0, 1.0), InputError);
  EXPECT_THROW(StarCurve(5, 1.0), InputError);
}

TEST(ResamplePolygon, EquallySpacedAlongASquareStartingAtTheFirstVertex) {
  const std::vector<Eigen::Vector2d> square = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const auto p = ResamplePolygon(square, 16);
  ASSERT_EQ(p.size(), 16u);
  EXPECT_EQ(p[0], Eigen::Vector2d(0, 0));
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR((p[(i + 1) % p.size()] - p[i]).norm(), 0.5, 1e-12);
  }
  EXPECT_NEAR((p[4] - Eigen::Vector2d(2, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(SignedArea(p)), 4.0, 1e-12);
  EXPECT_THROW(ResamplePolygon({{0, 0}, {1, 1}}, 10), InputError);
  EXPECT_THROW(ResamplePolygon(square, 2), InputError);
  EXPECT_THROW(ResamplePolygon({{0, 0}, {0, 0}, {0, 0}}, 10), InputError);
}

}  // namespace
}  // namespace trigrasp
