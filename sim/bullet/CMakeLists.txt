# The Bullet 3.24 adapter (double precision). Bullet's shipped BulletConfig.cmake
# names a library Debian does not ship, so it is found through pkg-config; the
# -float64 .pc adds -DBT_USE_DOUBLE_PRECISION, which must never meet the float
# libraries.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

add_library(trigrasp_sim_bullet
  src/bullet_engine.cpp
)
add_library(trigrasp::sim_bullet ALIAS trigrasp_sim_bullet)
# Only the engine API is needed from sim/, so this target stays below the
# registry that links it.
target_include_directories(trigrasp_sim_bullet PUBLIC include)
target_link_libraries(trigrasp_sim_bullet PUBLIC trigrasp::engine_api PRIVATE PkgConfig::BULLET trigrasp_fault trigrasp_options)
target_compile_definitions(trigrasp_sim_bullet PUBLIC TRIGRASP_WITH_BULLET=1)
