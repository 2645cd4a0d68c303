# bench
find_package(benchmark REQUIRED)

add_executable(bench_planner bench_planner.cpp)
target_link_libraries(bench_planner PRIVATE trigrasp::planner benchmark::benchmark trigrasp_options)
target_compile_definitions(bench_planner PRIVATE TRIGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TRIGRASP_BENCH_FLAGS="${TRIGRASP_BUILD_FLAGS_TEXT}")

# Engine throughput under the trial protocol (Bullet beside Box2D).
add_executable(bench_bullet bench_bullet.cpp)
target_link_libraries(bench_bullet PRIVATE trigrasp::sim_engines benchmark::benchmark trigrasp_options)
target_compile_definitions(bench_bullet PRIVATE TRIGRASP_BENCH_FLAGS="${TRIGRASP_BUILD_FLAGS_TEXT}")

# Trial-protocol throughput per engine: one-second trials, whole grasp trials, world creation.
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE trigrasp::sim_engines benchmark::benchmark trigrasp_options)
target_compile_definitions(bench_sim PRIVATE TRIGRASP_BENCH_FLAGS="${TRIGRASP_BUILD_FLAGS_TEXT}")

# The scaling study's stages (scaling_study.hpp, as `trigrasp scaling` times them) against N, with ->Complexity().
add_executable(bench_scaling bench_scaling.cpp)
target_link_libraries(bench_scaling PRIVATE trigrasp::planner_report benchmark::benchmark trigrasp_options)
target_compile_definitions(bench_scaling PRIVATE
  TRIGRASP_BENCH_FLAGS="${TRIGRASP_BUILD_FLAGS_TEXT}")
