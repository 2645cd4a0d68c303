# The planner: geometry, force closure, the T_pn partition and independent regions.
# Depends on Eigen only.
add_library(trigrasp_planner
  src/object.cpp
  src/object_io.cpp
  src/force_closure.cpp
  src/fc_space.cpp
  src/parallel.cpp
  src/partition.cpp
  src/independent_regions.cpp
  src/shapes.cpp
  src/atomic_file.cpp
  src/interval.cpp
  src/svg.cpp
  src/svg_writer.cpp
  src/text.cpp
  src/grasp_quality.cpp
  src/generators.cpp
  src/partition_quality.cpp
  src/margin.cpp
  src/optimal_regions.cpp
  src/region_planner.cpp
  src/region_oracle.cpp
  src/arc_certificate.cpp
)
add_library(trigrasp::planner ALIAS trigrasp_planner)
target_include_directories(trigrasp_planner PUBLIC include)
target_link_libraries(trigrasp_planner PUBLIC Eigen3::Eigen Threads::Threads PRIVATE trigrasp_options)
add_subdirectory(silhouette)
