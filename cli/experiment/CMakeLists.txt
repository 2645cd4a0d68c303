# Robustness experiments from a TOML spec: the matrix, sharded runs that
# resume, reports (tables and SVG plots) and CI regression on held rates.
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(trigrasp_experiment
  src/spec.cpp
  src/matrix.cpp
  src/runner.cpp
  src/merge.cpp
  src/cell_file.cpp
  src/report.cpp
  src/report_readers.cpp
  src/report_analysis.cpp
  src/report_tables.cpp
  src/report_figures.cpp
  src/report_metrics.cpp
  src/roc.cpp
  src/trial_metrics.cpp
  src/regression.cpp
  src/analysis.cpp
  src/demo.cpp
)
add_library(trigrasp::experiment ALIAS trigrasp_experiment)
target_include_directories(trigrasp_experiment PUBLIC include)
target_link_libraries(trigrasp_experiment
  PUBLIC trigrasp::sim trigrasp::sim_engines trigrasp::planner trigrasp::planner_report trigrasp_fault
  PRIVATE trigrasp::silhouette trigrasp::sim_report
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Threads::Threads trigrasp_options)
