add_library(clutter_core STATIC
  src/allocation.cpp
  src/analysis.cpp
  src/context.cpp
  src/mesh.cpp
  src/regions.cpp
  src/visibility.cpp
  src/weighting.cpp)
target_include_directories(clutter_core PUBLIC include PRIVATE src)
target_link_libraries(clutter_core PUBLIC Threads::Threads PRIVATE embree clutter_warnings)
add_library(clutter::core ALIAS clutter_core)
