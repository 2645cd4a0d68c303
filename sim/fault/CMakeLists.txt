# The fault switch of the gate's mutation test (fault.hpp), below the engine
# adapters and the protocol, which hold hooks.
add_library(trigrasp_fault src/fault.cpp)
target_include_directories(trigrasp_fault PUBLIC include)
target_link_libraries(trigrasp_fault PUBLIC trigrasp::support PRIVATE trigrasp_options)
