#include "trigrasp/planner/interval.hpp"

namespace trigrasp {

std::string FormatInterval(const CyclicInterval& run, int n) {
  if (run.count == 0) return "[]";
  if (run.count == 1) return "[" + std::to_string(run.first + 1) + "]";
  return "[" + std::to_string(run.first + 1) + ", " + std::to_string(run.last(n) + 1) + "]";
}

}  // namespace trigrasp
