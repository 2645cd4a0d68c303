find_package(GTest REQUIRED)
include(GoogleTest)

# One test file per header; each links the libraries it exercises.
function(trigrasp_add_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE trigrasp::planner GTest::gtest_main trigrasp_options)
  target_compile_definitions(${name} PRIVATE TRIGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

trigrasp_add_test(test_force_closure)
trigrasp_add_test(test_partition)
trigrasp_add_test(test_generators)
trigrasp_add_test(test_partition_quality)
# Silhouette import: reads the MPEG-7 PNGs beside the checkout when present.
find_package(ZLIB REQUIRED)
trigrasp_add_test(test_silhouette)
target_link_libraries(test_silhouette PRIVATE trigrasp::silhouette ZLIB::ZLIB)
if(TRIGRASP_WITH_BULLET)
  trigrasp_add_test(test_bullet_world)
  target_link_libraries(test_bullet_world PRIVATE trigrasp::sim_bullet)
endif()
# Physics validation (sim/): the protocol, the Box2D adapter, the registry.
foreach(t test_sim_protocol)
  trigrasp_add_test(${t})
  target_link_libraries(${t} PRIVATE trigrasp::sim_engines)
endforeach()
