# The reports of the planner's commands (plan, fcspace, quality, scaling):
# text, JSON and figures (plan_figures: the paper's Fig. 5-10), one
# definition each, which the CLI renders and the benchmarks and tests call.
find_package(nlohmann_json 3 REQUIRED)
add_library(trigrasp_planner_report
  src/plan_figures.cpp
  src/plan_report.cpp
  src/scaling_study.cpp
  src/partition_quality_report.cpp
  src/fc_space_report.cpp
)
add_library(trigrasp::planner_report ALIAS trigrasp_planner_report)
target_include_directories(trigrasp_planner_report PUBLIC include)
target_link_libraries(trigrasp_planner_report PUBLIC trigrasp_planner
                                               PRIVATE trigrasp::silhouette nlohmann_json::nlohmann_json trigrasp_options)
# The scaling study reports the build flags it was compiled with.
set_source_files_properties(src/scaling_study.cpp PROPERTIES COMPILE_DEFINITIONS
  "TRIGRASP_BUILD_FLAGS=\"${TRIGRASP_BUILD_FLAGS_TEXT}\"")
