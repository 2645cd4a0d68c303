# planner/: the support library at the bottom (support/), the planning
# library (its sources in one folder per concept, its headers in
# include/trigrasp/planner/), the reports of the planner's commands
# (report/) and the silhouette import (silhouette/). docs/architecture.md
# draws the layers.
add_subdirectory(support)

# The planner: geometry, force closure, the T_pn partition, the paper's
# independent regions and the optimal search with its oracle and
# certificate. Depends on the support library, Eigen and threads only.
add_library(trigrasp_planner
  geometry/object.cpp
  geometry/object_io.cpp
  geometry/shapes.cpp
  geometry/generators.cpp
  geometry/interval.cpp
  force_closure/force_closure.cpp
  force_closure/fc_space.cpp
  force_closure/grasp_quality.cpp
  force_closure/margin.cpp
  partition/partition.cpp
  partition/partition_quality.cpp
  regions/independent_regions.cpp
  regions/region_planner.cpp
  optimal/optimal_regions.cpp
  optimal/region_oracle.cpp
  optimal/arc_certificate.cpp
)
add_library(trigrasp::planner ALIAS trigrasp_planner)
target_include_directories(trigrasp_planner PUBLIC include)
target_link_libraries(trigrasp_planner PUBLIC trigrasp::support Eigen3::Eigen Threads::Threads PRIVATE trigrasp_options)

add_subdirectory(silhouette)
add_subdirectory(report)  # the quality study imports silhouettes
