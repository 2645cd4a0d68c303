# sim: physics validation. The protocol (trigrasp_sim) sits above the engine
# interface; each adapter is its own target in its own folder; the registry
# (trigrasp_sim_engines) is the one place that knows which adapters exist.

# The engine API: engine.hpp, its written contract and SceneError. Adapters
# link this target and nothing else of sim/, so they stay below the protocol.
add_library(trigrasp_engine_api INTERFACE)
add_library(trigrasp::engine_api ALIAS trigrasp_engine_api)
target_include_directories(trigrasp_engine_api INTERFACE include)
target_link_libraries(trigrasp_engine_api INTERFACE trigrasp::planner Eigen3::Eigen)

add_library(trigrasp_sim
  src/geometry.cpp
  src/preload.cpp
  src/directions.cpp
  src/statistics.cpp
  src/protocol.cpp
  src/judge.cpp
  src/validation.cpp
)
add_library(trigrasp::sim ALIAS trigrasp_sim)
target_link_libraries(trigrasp_sim PUBLIC trigrasp::engine_api trigrasp::planner Eigen3::Eigen Threads::Threads
                                    PRIVATE trigrasp_fault trigrasp_options)

add_library(trigrasp_sim_engines src/engines.cpp)
add_library(trigrasp::sim_engines ALIAS trigrasp_sim_engines)
target_link_libraries(trigrasp_sim_engines PUBLIC trigrasp::sim PRIVATE trigrasp_options)

# Box2D is the default engine and always built; Bullet and MuJoCo are optional.
add_subdirectory(box2d)
target_link_libraries(trigrasp_sim_engines PUBLIC trigrasp::sim_box2d)
if(TRIGRASP_WITH_BULLET AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bullet/CMakeLists.txt)
  add_subdirectory(bullet)
  target_link_libraries(trigrasp_sim_engines PUBLIC trigrasp::sim_bullet)
endif()
if(TRIGRASP_WITH_MUJOCO AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/CMakeLists.txt)
  add_subdirectory(mujoco)
  target_link_libraries(trigrasp_sim_engines PUBLIC trigrasp::sim_mujoco)
endif()
add_subdirectory(experiment)
add_subdirectory(cross_engine)
add_subdirectory(report)
