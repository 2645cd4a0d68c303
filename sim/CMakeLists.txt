# sim/: physics validation. From the bottom: the fault switch of the gate's
# mutation test (fault/), the engine API (engine_api/), one adapter per
# engine (box2d/, bullet/, mujoco/), the protocol over the engine API (this
# folder: trigrasp_sim), the registry, the one place that knows which
# adapters exist (engines/), the cross-engine pairing (cross_engine/) and
# the physics commands' reports (report/). docs/architecture.md draws the
# layers.
add_subdirectory(fault)
add_subdirectory(engine_api)

# Box2D is the default engine and always built; Bullet and MuJoCo are optional.
add_subdirectory(box2d)
if(TRIGRASP_WITH_BULLET AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bullet/CMakeLists.txt)
  add_subdirectory(bullet)
endif()
if(TRIGRASP_WITH_MUJOCO AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/CMakeLists.txt)
  add_subdirectory(mujoco)
endif()

# The protocol: trial geometry, preload, directions, statistics, the judge
# and the validation of planned regions, over the engine API.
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
target_include_directories(trigrasp_sim PUBLIC include)
target_link_libraries(trigrasp_sim PUBLIC trigrasp::engine_api trigrasp::planner Eigen3::Eigen Threads::Threads
                                    PRIVATE trigrasp_fault trigrasp_options)

add_subdirectory(engines)
add_subdirectory(cross_engine)
add_subdirectory(report)
