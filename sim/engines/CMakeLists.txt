# The engine registry: the one place that knows which adapters exist, above
# them and the protocol.
add_library(trigrasp_sim_engines src/engines.cpp)
add_library(trigrasp::sim_engines ALIAS trigrasp_sim_engines)
target_include_directories(trigrasp_sim_engines PUBLIC include)
target_link_libraries(trigrasp_sim_engines PUBLIC trigrasp::sim trigrasp::sim_box2d PRIVATE trigrasp_options)
if(TARGET trigrasp_sim_bullet)
  target_link_libraries(trigrasp_sim_engines PUBLIC trigrasp::sim_bullet)
endif()
if(TARGET trigrasp_sim_mujoco)
  target_link_libraries(trigrasp_sim_engines PUBLIC trigrasp::sim_mujoco)
endif()
