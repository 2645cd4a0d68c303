# Cross-engine comparison: the same trials judged by two engines, paired,
# with the disagreements explained. Above the registry (it runs any engines).
add_library(trigrasp_sim_cross src/cross_engine.cpp)
add_library(trigrasp::sim_cross ALIAS trigrasp_sim_cross)
target_include_directories(trigrasp_sim_cross PUBLIC include)
target_link_libraries(trigrasp_sim_cross PUBLIC trigrasp::sim_engines PRIVATE trigrasp_options)
