#include "trigrasp/planner/interval.hpp"

#include <algorithm>
#include <cmath>

namespace trigrasp {

std::string FormatInterval(const CyclicInterval& run, int n) {
  if (run.count == 0) return "[]";
  if (run.count == 1) return "[" + std::to_string(run.first + 1) + "]";
  return "[" + std::to_string(run.first + 1) + ", " + std::to_string(run.last(n) + 1) + "]";
}

std::string FormatCellRun(const CyclicInterval& run, int n) {
  if (run.count == 0) return "[]";
  if (run.count == 1) return "[" + std::to_string(run.first + 1) + "]";
  return "[" + std::to_string(run.first + 1) + ".." + std::to_string(run.last(n) + 1) + "]";
}

double WrapPosition(double s, int n) {
  double x = std::fmod(s - 1.0, static_cast<double>(n));
  if (x < 0) x += n;
  if (x >= n) x = 0.0;  // -tiny % n rounds to n
  return x + 1.0;
}

double PositionArc::end(int n) const { return WrapPosition(begin + length, n); }

double PositionArc::at(double f, int n) const { return WrapPosition(begin + f * length, n); }

bool PositionArc::contains(double s, int n) const {
  double d = std::fmod(s - begin, static_cast<double>(n));
  if (d < 0) d += n;
  return d <= length;
}

PositionArc SampleArc(const CyclicInterval& run, int n) {
  PositionArc a;
  a.begin = run.first + 1.0;
  a.length = run.count >= n ? static_cast<double>(n) : std::max(0, run.count - 1);
  return a;
}

}  // namespace trigrasp
