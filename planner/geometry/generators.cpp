#include "trigrasp/planner/generators.hpp"

#include "trigrasp/planner/planar.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/support/text.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

namespace trigrasp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kLengthIntervals = 1 << 14;

// Relative radius r(t) / r0 and its derivative.
void Radius(const FourierCurve& c, double t, double& r, double& dr) {
  r = 1.0;
  dr = 0.0;
  for (const auto& h : c.harmonics) {
    const double arg = h.k * t + h.p;
    r += h.a * std::cos(arg);
    dr -= h.a * h.k * std::sin(arg);
  }
  r *= c.radius;
  dr *= c.radius;
}

double Speed(const FourierCurve& c, double t) { return CurveTangent(c, t).norm(); }

// Three-point Gauss-Legendre rule for the arc length between t0 and t1.
double ArcLength(const FourierCurve& c, double t0, double t1) {
  static const double kNode = std::sqrt(0.6);
  const double mid = 0.5 * (t0 + t1), half = 0.5 * (t1 - t0);
  return half * (5.0 / 9.0 * Speed(c, mid - half * kNode) + 8.0 / 9.0 * Speed(c, mid) +
                 5.0 / 9.0 * Speed(c, mid + half * kNode));
}

// Cumulative arc length at t_m = 2 pi m / M, m = 0..M.
std::vector<double> CumulativeLength(const FourierCurve& c) {
  std::vector<double> s(kLengthIntervals + 1, 0.0);
  const double dt = 2.0 * kPi / kLengthIntervals;
  for (int m = 0; m < kLengthIntervals; ++m) {
    s[static_cast<size_t>(m + 1)] = s[static_cast<size_t>(m)] + ArcLength(c, m * dt, (m + 1) * dt);
  }
  return s;
}

std::string Describe(const FourierCurve& c) {
  std::ostringstream o;
  o << "r(t) = " << RoundTrip(c.radius) << " * (1";
  for (const auto& h : c.harmonics) o << " + " << RoundTrip(h.a) << " cos(" << h.k << " t + " << RoundTrip(h.p) << ")";
  o << "), x = " << RoundTrip(c.sx) << " r cos t, y = " << RoundTrip(c.sy) << " r sin t";
  return o.str();
}

}  // namespace

void CheckFourierCurve(const FourierCurve& c) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(c.radius)) throw InputError("Fourier curve: radius must be finite and > 0, got " + RoundTrip(c.radius));
  if (!positive(c.sx) || !positive(c.sy)) {
    throw InputError("Fourier curve: scales must be finite and > 0, got sx=" + RoundTrip(c.sx) +
                     " sy=" + RoundTrip(c.sy));
  }
  double sum = 0.0;
  for (const auto& h : c.harmonics) {
    if (h.k < 1) throw InputError("Fourier curve: harmonic frequency must be >= 1, got " + std::to_string(h.k));
    if (!std::isfinite(h.a) || !std::isfinite(h.p)) {
      throw InputError("Fourier curve: non-finite amplitude or phase at k=" + std::to_string(h.k));
    }
    sum += std::abs(h.a);
  }
  // r(t) >= r0 (1 - sum |a_k|) > 0: star-shaped, hence simple and regular.
  if (!(sum < 1.0)) {
    throw InputError("Fourier curve: sum of |a_k| must be < 1 so that r(t) > 0, got " + RoundTrip(sum));
  }
}

Eigen::Vector2d CurvePoint(const FourierCurve& c, double t) {
  double r = 0, dr = 0;
  Radius(c, t, r, dr);
  return {c.sx * r * std::cos(t), c.sy * r * std::sin(t)};
}

Eigen::Vector2d CurveTangent(const FourierCurve& c, double t) {
  double r = 0, dr = 0;
  Radius(c, t, r, dr);
  const double ct = std::cos(t), st = std::sin(t);
  return {c.sx * (dr * ct - r * st), c.sy * (dr * st + r * ct)};
}

double CurveLength(const FourierCurve& c) {
  CheckFourierCurve(c);
  return CumulativeLength(c).back();
}

Object SampleFourierCurve(const FourierCurve& c, int n, std::string name) {
  CheckFourierCurve(c);
  if (n < 6) throw InputError(name + ": need at least 6 samples, got " + std::to_string(n));
  const std::vector<double> s = CumulativeLength(c);
  const double length = s.back();
  const double dt = 2.0 * kPi / kLengthIntervals;
  std::vector<Eigen::Vector2d> points(static_cast<size_t>(n));
  std::vector<double> theta(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double target = length * k / n;
    // Interval m with s[m] <= target < s[m+1], then Newton on the arc length
    // inside it (ds/dt = |c'(t)| > 0, so the root is unique).
    const auto it = std::upper_bound(s.begin(), s.end(), target);
    const int m = std::clamp(static_cast<int>(it - s.begin()) - 1, 0, kLengthIntervals - 1);
    const double t0 = m * dt;
    double t =
        t0 + dt * (target - s[static_cast<size_t>(m)]) / (s[static_cast<size_t>(m + 1)] - s[static_cast<size_t>(m)]);
    for (int iter = 0; iter < 8; ++iter) {
      const double step = (s[static_cast<size_t>(m)] + ArcLength(c, t0, t) - target) / Speed(c, t);
      t -= step;
      if (std::abs(step) < 1e-15) break;
    }
    const Eigen::Vector2d d = CurveTangent(c, t);
    points[static_cast<size_t>(k)] = CurvePoint(c, t);
    // Left normal of a counter-clockwise curve points inward.
    theta[static_cast<size_t>(k)] = std::atan2(d.x(), -d.y());
  }
  return MakeObject(std::move(points), std::move(theta), std::move(name));
}

FourierCurve RandomFourierCurve(std::uint64_t seed, int max_k, double roughness, double max_aspect) {
  if (max_k < 2) throw InputError("random curve: max_k must be >= 2, got " + std::to_string(max_k));
  if (!(roughness > 0 && roughness < 1))
    throw InputError("random curve: roughness must be in (0, 1), got " + RoundTrip(roughness));
  if (!(max_aspect >= 1) || !std::isfinite(max_aspect)) {
    throw InputError("random curve: max_aspect must be finite and >= 1, got " + RoundTrip(max_aspect));
  }
  std::mt19937_64 rng(seed);
  FourierCurve c;
  double sum = 0.0;
  for (int k = 2; k <= max_k; ++k) {
    Harmonic h;
    h.k = k;
    h.a = Uniform01(rng) / k;
    h.p = 2.0 * kPi * Uniform01(rng);
    sum += h.a;
    c.harmonics.push_back(h);
  }
  if (sum > 0) {
    for (auto& h : c.harmonics) h.a *= roughness / sum;
  }
  c.sy = 1.0 + (max_aspect - 1.0) * Uniform01(rng);
  return c;
}

FourierCurve StarCurve(int arms, double depth, double radius) {
  if (arms < 2) throw InputError("star: need at least 2 arms, got " + std::to_string(arms));
  FourierCurve c;
  c.radius = radius;
  c.harmonics.push_back(Harmonic{arms, depth, 0.0});
  CheckFourierCurve(c);
  return c;
}

FourierCurve KidneyCurve(double dent, double radius) {
  if (!(dent > 0 && dent < 0.5)) throw InputError("kidney: dent must be in (0, 0.5), got " + RoundTrip(dent));
  // A smooth bump at t = pi/2 (Fejer weights 1 - k/5 for k = 1..4) pushed
  // into a wide oval: the top side becomes concave.
  FourierCurve c;
  c.radius = radius;
  c.sx = 1.5;
  for (int k = 1; k <= 4; ++k) {
    c.harmonics.push_back(Harmonic{k, -dent * (1.0 - k / 5.0), -k * kPi / 2.0});
  }
  CheckFourierCurve(c);
  return c;
}

std::vector<Eigen::Vector2d> ResamplePolygon(const std::vector<Eigen::Vector2d>& points, int n) {
  const size_t m = points.size();
  if (m < 3) throw InputError("resample: need at least 3 points, got " + std::to_string(m));
  if (n < 3) throw InputError("resample: need at least 3 output points, got " + std::to_string(n));
  for (size_t i = 0; i < m; ++i) {
    if (!std::isfinite(points[i].x()) || !std::isfinite(points[i].y())) {
      throw InputError("resample: point " + std::to_string(i + 1) + " is not finite");
    }
  }
  std::vector<double> s(m + 1, 0.0);
  for (size_t i = 0; i < m; ++i) s[i + 1] = s[i] + (points[(i + 1) % m] - points[i]).norm();
  const double length = s[m];
  if (!(length > 0)) throw InputError("resample: the polygon has zero perimeter");
  std::vector<Eigen::Vector2d> out(static_cast<size_t>(n));
  size_t e = 0;
  for (int k = 0; k < n; ++k) {
    const double target = length * k / n;
    while (e + 1 < m && s[e + 1] <= target) ++e;
    const double len = s[e + 1] - s[e];
    const double f = len > 0 ? (target - s[e]) / len : 0.0;
    out[static_cast<size_t>(k)] = points[e] + f * (points[(e + 1) % m] - points[e]);
  }
  return out;
}

int CountReflexVertices(const std::vector<Eigen::Vector2d>& points, double tol) {
  const size_t m = points.size();
  if (m < 3) return 0;
  const double orientation = SignedArea(points) >= 0 ? 1.0 : -1.0;
  int reflex = 0;
  for (size_t i = 0; i < m; ++i) {
    const Eigen::Vector2d a = points[i] - points[(i + m - 1) % m];
    const Eigen::Vector2d b = points[(i + 1) % m] - points[i];
    const double cross = orientation * Cross(a, b);
    if (cross < -tol * a.norm() * b.norm()) ++reflex;
  }
  return reflex;
}

std::vector<ScenarioObject> MakeScenarioObjects() {
  std::vector<ScenarioObject> out;
  auto add = [&](std::string file, std::string comment, bool concave, Object object) {
    out.push_back(ScenarioObject{std::move(file), std::move(comment), concave, std::move(object)});
  };
  const std::string regen = "Regenerate with: trigrasp generate-objects (planner/geometry/generators.cpp).\n";

  add("ellipse40.csv",
      "The paper's Example 1: the ellipse x = cos t, y = 3 sin t at t = 2 pi k / 40, k = 0..39,\n"
      "counter-clockwise, point 1 is (1, 0), exact inward normals: MakeEllipse(40, 1, 3).\n" +
          regen + "Use mu = 0.3.",
      false, MakeEllipse(40, 1.0, 3.0));

  struct Generated {
    const char* file;
    const char* what;
    bool concave;
    int n;
    FourierCurve curve;
    std::string how;
  };
  constexpr std::uint64_t kBlob223Seed = 223;
  constexpr std::uint64_t kBlob400Seed = 400;
  constexpr std::uint64_t kOval150Seed = 150;
  const std::vector<Generated> generated = {
      {"blob223.csv", "A smooth irregular concave object of 223 points, like the paper's Example 2.", true, 223,
       RandomFourierCurve(kBlob223Seed, 6, 0.45, 1.6),
       "RandomFourierCurve(seed=223, max_k=6, roughness=0.45, max_aspect=1.6)"},
      {"star5_300.csv", "A five-armed star, concave between the arms.", true, 300, StarCurve(5, 0.15),
       "StarCurve(arms=5, depth=0.15)"},
      {"kidney180.csv", "A kidney (bean) with a dent in its top side.", true, 180, KidneyCurve(0.22),
       "KidneyCurve(dent=0.22)"},
      {"oval150.csv", "A convex irregular oval.", false, 150, RandomFourierCurve(kOval150Seed, 4, 0.04, 1.5),
       "RandomFourierCurve(seed=150, max_k=4, roughness=0.04, max_aspect=1.5)"},
      {"blob400.csv", "A larger irregular concave object of 400 points.", true, 400,
       RandomFourierCurve(kBlob400Seed, 8, 0.5, 1.3),
       "RandomFourierCurve(seed=400, max_k=8, roughness=0.5, max_aspect=1.3)"},
  };
  for (const auto& g : generated) {
    std::string name(g.file);
    name.erase(name.find('.'));
    std::ostringstream comment;
    comment << g.what << "\n"
            << "Generator: SampleFourierCurve(" << g.how << ", n=" << g.n << "),\n"
            << "points equally spaced in arc length from t = 0, counter-clockwise, exact inward normals.\n"
            << "Curve: " << Describe(g.curve) << "\n"
            << regen;
    add(g.file, comment.str(), g.concave, SampleFourierCurve(g.curve, g.n, name));
  }
  return out;
}

}  // namespace trigrasp
