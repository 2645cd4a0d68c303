# The support library at the bottom of every other: the input error, the one
# number-formatting layer (text), the SVG writer and the plots over it,
# atomic files and the folder lock, the thread pool (parallel), progress and
# interruption, and the parsing of option values. Nothing here knows about
# grasps.
add_library(trigrasp_support
  src/input_error.cpp
  src/text.cpp
  src/svg_writer.cpp
  src/plot.cpp
  src/atomic_file.cpp
  src/folder_lock.cpp
  src/parallel.cpp
  src/progress.cpp
  src/option_values.cpp
)
add_library(trigrasp::support ALIAS trigrasp_support)
target_include_directories(trigrasp_support PUBLIC include)
target_link_libraries(trigrasp_support PUBLIC Eigen3::Eigen Threads::Threads PRIVATE trigrasp_options)
