# Objects from silhouette images: the PNG reader (libpng) and boundary
# tracing. Kept apart from the planner, which depends on Eigen and the support library only.
find_package(PNG REQUIRED)
add_library(trigrasp_silhouette
  src/png.cpp
  src/silhouette.cpp
)
add_library(trigrasp::silhouette ALIAS trigrasp_silhouette)
target_include_directories(trigrasp_silhouette PUBLIC include)
target_link_libraries(trigrasp_silhouette PUBLIC trigrasp::planner PRIVATE PNG::PNG trigrasp_options)
