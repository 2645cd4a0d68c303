# bench
find_package(benchmark REQUIRED)

add_executable(bench_planner bench_planner.cpp)
target_link_libraries(bench_planner PRIVATE trigrasp::planner benchmark::benchmark trigrasp_options)
