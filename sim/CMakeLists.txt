# sim: added by the physics-validation work
if(TRIGRASP_WITH_BULLET)
  add_subdirectory(bullet)
endif()
