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
  src/folder_lock.cpp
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
  src/progress.cpp
  src/option_values.cpp
)
add_library(trigrasp::planner ALIAS trigrasp_planner)
target_include_directories(trigrasp_planner PUBLIC include)
target_link_libraries(trigrasp_planner PUBLIC Eigen3::Eigen Threads::Threads PRIVATE trigrasp_options)

# The reports of the planner's commands (plan, fcspace, quality, scaling): text, JSON
# and figures, one definition each, which the CLI renders and the benchmarks
# and tests call.
find_package(nlohmann_json 3 REQUIRED)
add_library(trigrasp_planner_report
  src/plan_report.cpp
  src/scaling_study.cpp
  src/partition_quality_report.cpp
  src/fc_space_report.cpp
)
add_library(trigrasp::planner_report ALIAS trigrasp_planner_report)
target_link_libraries(trigrasp_planner_report PUBLIC trigrasp_planner PRIVATE nlohmann_json::nlohmann_json trigrasp_options)
# The scaling study reports the build flags it was compiled with.
set_source_files_properties(src/scaling_study.cpp PROPERTIES COMPILE_DEFINITIONS
  "TRIGRASP_BUILD_FLAGS=\"${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE} -Wall -Wextra -Wpedantic -ffp-contract=off\"")
add_subdirectory(silhouette)
