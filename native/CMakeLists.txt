add_library(clutter_core STATIC
  src/allocation.cpp
  src/analysis.cpp
  src/analysis_settings.cpp
  src/batches.cpp
  src/context.cpp
  src/fixed_clutter.cpp
  src/hull.cpp
  src/job.cpp
  src/job_settings.cpp
  src/library.cpp
  src/mesh.cpp
  src/patterns.cpp
  src/physics.cpp
  src/physics_shapes.cpp
  src/placed_items.cpp
  src/placement.cpp
  src/placement_rules.cpp
  src/pose.cpp
  src/region_map.cpp
  src/region_shape.cpp
  src/regions.cpp
  src/scene_units.cpp
  src/shape.cpp
  src/shells.cpp
  src/tags.cpp
  src/visibility.cpp
  src/weighting.cpp)
target_include_directories(clutter_core PUBLIC include PRIVATE src)
target_link_libraries(clutter_core PUBLIC Threads::Threads PRIVATE embree PkgConfig::ODE clutter_galib clutter_warnings)
add_library(clutter::core ALIAS clutter_core)
# A user of the core sees include/ (clutter/clutter.h, its front door); what is built with it and
# reaches its parts, the module, the C++ tests and the benchmarks, links this instead for src/.
add_library(clutter_internal INTERFACE)
target_include_directories(clutter_internal INTERFACE src)
target_link_libraries(clutter_internal INTERFACE clutter_core)
add_library(clutter::internal ALIAS clutter_internal)
