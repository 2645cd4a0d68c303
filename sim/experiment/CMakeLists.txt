# Robustness experiments from a TOML spec: the matrix, sharded runs that
# resume, reports (tables and SVG plots) and CI regression on held rates.
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# The fault switch of the gate's mutation test, below the engine adapters
# and the protocol, which hold hooks (fault.hpp).
add_library(trigrasp_fault src/fault.cpp)
target_include_directories(trigrasp_fault PUBLIC include)
target_link_libraries(trigrasp_fault PUBLIC trigrasp::planner PRIVATE trigrasp_options)

add_library(trigrasp_experiment
  src/spec.cpp
  src/matrix.cpp
  src/runner.cpp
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
  PUBLIC trigrasp::sim trigrasp::sim_engines trigrasp::planner trigrasp_fault
  PRIVATE trigrasp::silhouette
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Threads::Threads trigrasp_options)
