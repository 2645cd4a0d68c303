#pragma once
/// @file plan_report.hpp
/// What `trigrasp plan` prints and writes for one plan: the paper-style text
/// report (cells of maximum C, independent regions, certified arcs, the
/// optimality line, timing), the JSON document and the figures (Fig. 5,
/// 6/9 and 7/10).

#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/region_planner.hpp"

#include <string>
#include <utility>
#include <vector>

namespace trigrasp {

/// The request a plan answers, as the report states it. Invariant: the
/// plan was made with with_partition (the report needs T_pn).
struct PlanRequest {
  std::string label;     ///< Object name (ObjectFileLabel of the source).
  std::string source;    ///< Object file as given.
  int grasps = 3;        ///< Grasps asked for (0: T_pn only).
  int cells = 8;         ///< paper: cells of maximum C Algorithm 2 was applied to.
  long long budget = 0;  ///< optimal: the search's node budget.
};

/// The text report (ends with the timing table). Throws InputError when the
/// plan has no partition.
std::string FormatPlanReport(const Object& object, const Plan& plan, const PlanRequest& request);

/// The JSON document: two-space indent at the top level, one cell or grasp
/// per line, everything else compact. Throws InputError when the plan has no
/// partition.
std::string FormatPlanJson(const Object& object, const Plan& plan, const PlanRequest& request);

/// The figures as (path, SVG) in @p dir: ppn.svg, tpn.svg and regions-R.svg
/// for each grasp R (1-based). Throws InputError when the plan has no partition.
std::vector<std::pair<std::string, std::string>> RenderPlanFigures(const Object& object, const Plan& plan,
                                                                   const PlanRequest& request, const std::string& dir);

}  // namespace trigrasp
