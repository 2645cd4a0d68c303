# The Box2D 2.4.1 adapter.
find_package(box2d 2.4.1 REQUIRED CONFIG)

add_library(trigrasp_sim_box2d
  src/box2d_engine.cpp
)
add_library(trigrasp::sim_box2d ALIAS trigrasp_sim_box2d)
target_include_directories(trigrasp_sim_box2d PUBLIC include)
target_link_libraries(trigrasp_sim_box2d PUBLIC trigrasp::engine_api PRIVATE box2d::box2d trigrasp_fault trigrasp_options)
# The library's own b2_version still says 2.4.0 in the 2.4.1 release; report the package version.
target_compile_definitions(trigrasp_sim_box2d PRIVATE TRIGRASP_BOX2D_VERSION="${box2d_VERSION}")
