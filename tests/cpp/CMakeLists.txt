add_executable(clutter_tests
  allocation_test.cpp
  analysis_test.cpp
  batches_test.cpp
  context_test.cpp
  fixed_clutter_test.cpp
  hull_test.cpp
  job_test.cpp
  library_test.cpp
  mesh_test.cpp
  ode_errors_test.cpp
  parallel_test.cpp
  patterns_test.cpp
  physics_test.cpp
  placed_items_test.cpp
  placement_rules_test.cpp
  pose_test.cpp
  region_map_test.cpp
  region_shape_test.cpp
  regions_test.cpp
  scene_units_test.cpp
  shells_test.cpp
  shape_test.cpp
  tags_test.cpp
  visibility_test.cpp
  weighting_test.cpp)
target_link_libraries(clutter_tests PRIVATE clutter::internal GTest::gtest_main clutter_warnings)
# The front door's user: the public headers only (front_door_test.cpp).
add_executable(clutter_front_door_test front_door_test.cpp)
target_link_libraries(clutter_front_door_test PRIVATE clutter::core GTest::gtest_main clutter_warnings)
include(GoogleTest)
gtest_discover_tests(clutter_tests DISCOVERY_TIMEOUT 60)
gtest_discover_tests(clutter_front_door_test DISCOVERY_TIMEOUT 60)
