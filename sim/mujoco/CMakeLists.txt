# The MuJoCo 2.2.2 adapter. The model is built from an MJCF string through
# MuJoCo's virtual file system: no file is read or written.
find_package(mujoco 2.2.2 REQUIRED CONFIG)
# Debian's package config also names /usr/include/libqhull_r/, which only
# libqhull-dev installs and MuJoCo's public headers never include: keep the
# include directories that exist.
get_target_property(trigrasp_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(trigrasp_mujoco_existing "")
foreach(dir IN LISTS trigrasp_mujoco_includes)
  if(EXISTS "${dir}")
    list(APPEND trigrasp_mujoco_existing "${dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${trigrasp_mujoco_existing}")

add_library(trigrasp_sim_mujoco
  src/mujoco_engine.cpp
  src/mujoco_model.cpp
  src/disc_prism.cpp
)
add_library(trigrasp::sim_mujoco ALIAS trigrasp_sim_mujoco)
# Only the engine API is needed from sim/, so this target stays below the
# registry that links it.
target_include_directories(trigrasp_sim_mujoco PUBLIC include PRIVATE src)
target_link_libraries(trigrasp_sim_mujoco PUBLIC trigrasp::engine_api PRIVATE mujoco::mujoco trigrasp_options)
target_compile_definitions(trigrasp_sim_mujoco PUBLIC TRIGRASP_WITH_MUJOCO=1)
