# The reports of the physics commands (judge, cross-engine, validate,
# simulate), each run and rendered here - JSON, Markdown, CSV and the lines
# a command prints - so that a command parses its options, calls one
# function and writes what it returns. Above the cross-engine pairing, which
# the cross-engine and validate reports use.
find_package(nlohmann_json 3 REQUIRED)

add_library(trigrasp_sim_report
  src/physics_report.cpp
  src/judge_report.cpp
  src/cross_engine_report.cpp
  src/validate_report.cpp
  src/simulate_report.cpp
  src/trial_trace.cpp
)
add_library(trigrasp::sim_report ALIAS trigrasp_sim_report)
target_include_directories(trigrasp_sim_report PUBLIC include)
target_link_libraries(trigrasp_sim_report PUBLIC trigrasp::sim_cross nlohmann_json::nlohmann_json
                                          PRIVATE trigrasp_options)
