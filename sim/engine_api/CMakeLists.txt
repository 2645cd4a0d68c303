# The engine API: engine.hpp, its written contract and SceneError, and the
# scene checks every adapter makes (scene_check.hpp). Adapters link this
# target and nothing else of sim/, so they stay below the protocol.
add_library(trigrasp_engine_api INTERFACE)
add_library(trigrasp::engine_api ALIAS trigrasp_engine_api)
target_include_directories(trigrasp_engine_api INTERFACE include)
target_link_libraries(trigrasp_engine_api INTERFACE trigrasp::planner Eigen3::Eigen)
