find_package(GTest REQUIRED)
include(GoogleTest)

# One test file per header; each links the libraries it exercises. Every
# test carries one label: unit (the libraries, no physics), physics (runs an
# engine), cli (runs the trigrasp program); the cluster recipes add cluster,
# the mutation test mutation, the crash-safety tests fault. `ctest -L unit` runs one group.
function(trigrasp_add_test name)
  cmake_parse_arguments(T "" "LABEL" "" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  add_executable(${name} ${name}.cpp ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE trigrasp::planner GTest::gtest_main trigrasp_options)
  target_compile_definitions(${name} PRIVATE TRIGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${T_LABEL})
endfunction()

trigrasp_add_test(test_force_closure)
trigrasp_add_test(test_flat_map)
trigrasp_add_test(test_partition)
trigrasp_add_test(test_generators)
trigrasp_add_test(test_partition_quality)
trigrasp_add_test(test_region_oracle)
trigrasp_add_test(test_arc_certificate)
target_link_libraries(test_arc_certificate PRIVATE trigrasp::planner_report)
# Silhouette import: reads the MPEG-7 PNGs beside the checkout when present;
# its fixtures are written by libpng (support/png_writer.hpp).
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
trigrasp_add_test(test_silhouette)
target_link_libraries(test_silhouette PRIVATE trigrasp::silhouette PNG::PNG ZLIB::ZLIB)
trigrasp_add_test(test_svg)
target_link_libraries(test_svg PRIVATE trigrasp::planner_report)
# The plan figures' layout on the scenario objects and the MPEG-7 silhouettes.
trigrasp_add_test(test_figure_layout)
target_link_libraries(test_figure_layout PRIVATE trigrasp::planner_report trigrasp::silhouette)
# Runs the built trigrasp program on temporary files.
find_package(nlohmann_json 3 REQUIRED)
trigrasp_add_test(test_cli LABEL cli)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json PNG::PNG ZLIB::ZLIB)
target_compile_definitions(test_cli PRIVATE TRIGRASP_CLI_PATH="$<TARGET_FILE:trigrasp>")
add_dependencies(test_cli trigrasp)
# Hostile input for every command: exit 2, one printable stderr line, no output.
trigrasp_add_test(test_hostile_input LABEL cli)
target_link_libraries(test_hostile_input PRIVATE trigrasp::experiment PNG::PNG ZLIB::ZLIB)
target_compile_definitions(test_hostile_input PRIVATE TRIGRASP_CLI_PATH="$<TARGET_FILE:trigrasp>")
add_dependencies(test_hostile_input trigrasp)
trigrasp_add_test(test_independent_regions)
# The reports of plan, fcspace, quality and scaling (planner_report).
foreach(t test_plan_report test_fc_space_report test_partition_quality_report test_scaling_study)
  trigrasp_add_test(${t})
  target_link_libraries(${t} PRIVATE trigrasp::planner_report nlohmann_json::nlohmann_json)
endforeach()
trigrasp_add_test(test_region_planner)
trigrasp_add_test(test_fc_space)
trigrasp_add_test(test_object_io)
trigrasp_add_test(test_object)
# The lock on an output folder (folder_lock.hpp).
trigrasp_add_test(test_folder_lock)
# Progress bars and the SIGINT, SIGTERM and SIGHUP handling of long runs (progress.hpp).
trigrasp_add_test(test_progress)
trigrasp_add_test(test_option_values)
trigrasp_add_test(test_text)
trigrasp_add_test(test_plot)
# Inputs the fuzz harnesses (tests/fuzz/) found, replayed in every build.
trigrasp_add_test(test_fuzz_regressions)
if(TRIGRASP_WITH_BULLET)
  trigrasp_add_test(test_bullet_world LABEL physics)
  target_link_libraries(test_bullet_world PRIVATE trigrasp::sim_bullet)
endif()
if(TRIGRASP_WITH_MUJOCO)
  # The MuJoCo adapter's closed-form narrow phase (its private header).
  trigrasp_add_test(test_mujoco_collision LABEL physics)
  target_link_libraries(test_mujoco_collision PRIVATE trigrasp::sim_mujoco)  # and MuJoCo, through it
  target_include_directories(test_mujoco_collision PRIVATE ${PROJECT_SOURCE_DIR}/sim/mujoco/src)
endif()
# Physics validation (sim/): the protocol, the Box2D adapter, the registry.
foreach(t test_sim_geometry test_sim_preload test_sim_statistics test_sim_protocol test_sim_validation test_sim_judge test_conformance)
  trigrasp_add_test(${t} LABEL physics)
  target_link_libraries(${t} PRIVATE trigrasp::sim_engines)
endforeach()
trigrasp_add_test(test_sim_cli LABEL cli)
target_compile_definitions(test_sim_cli PRIVATE TRIGRASP_BINARY="$<TARGET_FILE:trigrasp>")
add_dependencies(test_sim_cli trigrasp)
target_link_libraries(test_sim_cli PRIVATE trigrasp::sim)  # QualityForMagnitude, the default it checks
if(TRIGRASP_WITH_BULLET)
  target_compile_definitions(test_sim_cli PRIVATE TRIGRASP_WITH_BULLET=1)
endif()
# Experiments (cli/experiment/) and the Ferrari-Canny baseline grasp quality.
trigrasp_add_test(test_grasp_quality)
foreach(t test_experiment_spec test_experiment_runner test_experiment_regression test_experiment_analysis
          test_experiment_metrics)
  trigrasp_add_test(${t} LABEL physics)
  target_link_libraries(${t} PRIVATE trigrasp::experiment)
endforeach()
target_link_libraries(test_experiment_regression PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(test_experiment_runner PRIVATE nlohmann_json::nlohmann_json)
# Friction lower than planned: the friction_error axis, the planned friction margin.
trigrasp_add_test(test_friction_error LABEL physics)
target_link_libraries(test_friction_error PRIVATE trigrasp::experiment trigrasp::sim_engines nlohmann_json::nlohmann_json)
target_link_libraries(test_experiment_metrics PRIVATE nlohmann_json::nlohmann_json)
# The CI regression gate: ci.toml against the committed baseline, then
# the same spec in two shards (one thread each) merged to the same bytes.
set(TRIGRASP_CI_SPEC ${PROJECT_SOURCE_DIR}/scenarios/experiments/ci.toml)
set(TRIGRASP_CI_OUT ${CMAKE_CURRENT_BINARY_DIR}/experiment_ci)
add_test(NAME experiment_ci_regression
  COMMAND trigrasp experiment ${TRIGRASP_CI_SPEC} --out ${TRIGRASP_CI_OUT}/whole --restart --quiet --threads 2
          --check ${PROJECT_SOURCE_DIR}/results/baselines/ci.json)
set_tests_properties(experiment_ci_regression PROPERTIES FIXTURES_SETUP experiment_ci TIMEOUT 900 LABELS cli)
# Bad baselines (truncated, alpha out of range, a fault's, another spec's or
# protocol's, no rows, the old format, missing): exit 2 before any trial.
add_test(NAME experiment_ci_bad_baseline
  COMMAND ${CMAKE_COMMAND} -DTRIGRASP=$<TARGET_FILE:trigrasp> -DSPEC=${TRIGRASP_CI_SPEC}
          -DBASELINE=${PROJECT_SOURCE_DIR}/results/baselines/ci.json -DOUT=${TRIGRASP_CI_OUT}/bad_baseline
          -P ${CMAKE_CURRENT_SOURCE_DIR}/experiment_ci_bad_baseline.cmake)
set_tests_properties(experiment_ci_bad_baseline PROPERTIES LABELS cli)
foreach(k 1 2)
  add_test(NAME experiment_ci_shard${k}
    COMMAND trigrasp experiment ${TRIGRASP_CI_SPEC} --out ${TRIGRASP_CI_OUT}/shard${k} --shard ${k}/2 --restart --quiet --threads 1)
  set_tests_properties(experiment_ci_shard${k} PROPERTIES FIXTURES_SETUP experiment_ci TIMEOUT 3600 LABELS cli)
endforeach()
add_test(NAME experiment_ci_merge
  COMMAND ${CMAKE_COMMAND} -DTRIGRASP=$<TARGET_FILE:trigrasp> -DOUT=${TRIGRASP_CI_OUT}
          -DBASELINE=${PROJECT_SOURCE_DIR}/results/baselines/ci.json
          -P ${PROJECT_SOURCE_DIR}/.ci/experiment_merge_check.cmake)
set_tests_properties(experiment_ci_merge PROPERTIES FIXTURES_REQUIRED experiment_ci LABELS cli)
# SIGINT, SIGTERM, SIGHUP on a run: finished cells kept, exit 128 + the signal, resumed to
# the same bytes; the folder lock; no silent overwrite of another spec's folder.
add_test(NAME experiment_interrupt
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/experiment_interrupt.sh $<TARGET_FILE:trigrasp> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/experiment_interrupt)
set_tests_properties(experiment_interrupt PROPERTIES TIMEOUT 900 LABELS cli)
# SIGINT, SIGTERM and SIGHUP on validate, judge, cross-engine, demo, quality and scaling:
# finished work written and marked, a message, exit 128 + the signal; progress bars with an
# ETA on a terminal.
add_test(NAME cli_interrupt
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_interrupt.sh $<TARGET_FILE:trigrasp> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/cli_interrupt)
set_tests_properties(cli_interrupt PROPERTIES TIMEOUT 600 LABELS cli)
# Crash safety (label fault; exit 77 = skipped without strace's ptrace or mount): a kill
# before every write and rename of experiment and merge, then a rerun to the clean bytes;
# a full tmpfs and a read-only bind mount (exit 4 naming the OS's reason, old outputs kept).
foreach(t kill_points io_errors)
  add_test(NAME experiment_${t}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/experiment_${t}.sh $<TARGET_FILE:trigrasp> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/experiment_${t})
  set_tests_properties(experiment_${t} PROPERTIES LABELS "cli;fault" SKIP_RETURN_CODE 77 TIMEOUT 600)
endforeach()
trigrasp_add_test(test_cross_engine LABEL physics)
# Every command of the README with tiny counts (docs/testing.md).
add_test(NAME readme_smoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readme_smoke.sh $<TARGET_FILE:trigrasp> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/readme_smoke)
set_tests_properties(readme_smoke PROPERTIES TIMEOUT 900 LABELS cli)
# The whole tree against .clang-format, and no tracker numbers in it
# (skipped when clang-format or the git checkout is missing).
add_test(NAME clang_format COMMAND ${PROJECT_SOURCE_DIR}/.ci/format-check --tree)
set_tests_properties(clang_format PROPERTIES SKIP_RETURN_CODE 77 LABELS unit)
target_link_libraries(test_cross_engine PRIVATE trigrasp::sim_cross)
# The physics commands' reports (sim/report).
trigrasp_add_test(test_sim_report LABEL physics)
target_link_libraries(test_sim_report PRIVATE trigrasp::sim_report)
# A trial watched step by step (simulate --trace).
trigrasp_add_test(test_trial_trace LABEL physics)
target_link_libraries(test_trial_trace PRIVATE trigrasp::sim_report)
# The optimal planner against the brute-force oracle on scenario objects and
# the MPEG-7 silhouettes (skipped when absent).
trigrasp_add_test(test_optimal_regions)
target_link_libraries(test_optimal_regions PRIVATE trigrasp::silhouette)
# The margin predicate against FerrariCannyQuality on random triples.
trigrasp_add_test(test_margin)
# Cluster recipes (label cluster, in the default run; exit 77 = skipped when
# Slurm or GNU parallel is absent): a private one-node Slurm cluster and GNU
# parallel, each merged to the bytes of the unsharded run.
foreach(c slurm parallel)
  add_test(NAME cluster_${c}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster_${c}.sh $<TARGET_FILE:trigrasp> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/cluster_${c})
  set_tests_properties(cluster_${c} PROPERTIES LABELS "cli;cluster" SKIP_RETURN_CODE 77 TIMEOUT 1800 RUN_SERIAL TRUE)
endforeach()
# Mutation test of the CI gate (label mutation): off by default, it runs the
# gate once per fault; cmake -DTRIGRASP_MUTATION_TESTS=ON adds it.
option(TRIGRASP_MUTATION_TESTS "Add the mutation test of the CI held-rate gate (slow)" OFF)
if(TRIGRASP_MUTATION_TESTS)
  add_test(NAME mutation_gate
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mutation_gate.sh $<TARGET_FILE:trigrasp> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/mutation_gate)
  set_tests_properties(mutation_gate PROPERTIES LABELS "cli;mutation" TIMEOUT 7200)
endif()
