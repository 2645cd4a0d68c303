# The experiment layer (experiment/): the application library above the
# planner and the simulator, which the commands, the Python module and the
# tests call.
add_subdirectory(experiment)

find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(trigrasp
  main.cpp
  cmd_plan.cpp
  cmd_fcspace.cpp
  cmd_experiment.cpp
  cmd_table.cpp
  cmd_merge.cpp
  cmd_generate.cpp
  cmd_import.cpp
  cmd_quality.cpp
)
target_include_directories(trigrasp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trigrasp PRIVATE trigrasp::planner trigrasp::planner_report trigrasp::silhouette CLI11::CLI11 nlohmann_json::nlohmann_json trigrasp_options)
target_link_libraries(trigrasp PRIVATE trigrasp::experiment)
# Physics commands (simulate, validate, judge, cross-engine): each parses
# its options, calls its report (sim/report) and writes what it returns.
target_sources(trigrasp PRIVATE cmd_demo.cpp cmd_simulate.cpp cmd_validate.cpp cmd_judge.cpp)
target_sources(trigrasp PRIVATE cmd_cross_engine.cpp)
target_link_libraries(trigrasp PRIVATE trigrasp::sim_engines trigrasp::sim_report)
# Scaling study (planner_report's scaling_study, which records the build flags).
target_sources(trigrasp PRIVATE cmd_scaling.cpp)
# demo runs the paper's spec compiled in, so the paper's published numbers
# have one home (scenarios/experiments/paper.toml); editing it reconfigures.
set(TRIGRASP_PAPER_SPEC ${PROJECT_SOURCE_DIR}/scenarios/experiments/paper.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TRIGRASP_PAPER_SPEC})
file(READ ${TRIGRASP_PAPER_SPEC} TRIGRASP_PAPER_SPEC_TEXT)
configure_file(demo_spec.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/demo_spec.hpp @ONLY)
target_include_directories(trigrasp PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
