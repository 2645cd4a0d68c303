#include "trigrasp/planner/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace trigrasp {

Object MakeEllipse(int n, double a, double b) {
  if (n < 6 || !(a > 0) || !(b > 0) || !std::isfinite(a) || !std::isfinite(b)) {
    std::ostringstream m;
    m << "ellipse: need n >= 6 and finite a, b > 0, got n=" << n << " a=" << a << " b=" << b;
    throw InputError(m.str());
  }
  std::vector<Eigen::Vector2d> p(static_cast<size_t>(n));
  std::vector<double> theta(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * std::numbers::pi * k / n;
    p[static_cast<size_t>(k)] = {a * std::cos(t), b * std::sin(t)};
    // The outward normal is the gradient of x^2/a^2 + y^2/b^2: (cos t / a, sin t / b).
    theta[static_cast<size_t>(k)] = std::atan2(-std::sin(t) / b, -std::cos(t) / a);
  }
  std::ostringstream name;
  name << "ellipse" << n;
  return MakeObject(std::move(p), std::move(theta), name.str());
}

Object MakeDisc(int n, double r) {
  Object o = MakeEllipse(n, r, r);
  o.name = "disc" + std::to_string(n);
  return o;
}

Object MakePolar(int n, const std::string& name, const std::function<double(double)>& radius, double y_scale) {
  std::vector<Eigen::Vector2d> p;
  p.reserve(static_cast<size_t>(std::max(n, 0)));
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * std::numbers::pi * k / n;
    const double r = radius(t);
    p.emplace_back(r * std::cos(t), y_scale * r * std::sin(t));
  }
  return MakeObject(std::move(p), std::nullopt, name);
}

Object MakeIrregular(int n) {
  return MakePolar(
      n, "irregular", [](double t) { return 1.0 + 0.25 * std::cos(3 * t + 0.4) + 0.08 * std::cos(5 * t + 1.3); }, 1.2);
}

}  // namespace trigrasp
