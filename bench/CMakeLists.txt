add_executable(clutter_bench core_bench.cpp)
target_link_libraries(clutter_bench PRIVATE clutter::internal embree benchmark::benchmark clutter_warnings)
target_include_directories(clutter_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp)  # shapes.h

add_executable(clutter_placement_bench placement_bench.cpp)
target_link_libraries(clutter_placement_bench PRIVATE clutter::internal PkgConfig::ODE clutter_warnings)
target_include_directories(clutter_placement_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp)

add_executable(clutter_hull_bench hull_bench.cpp)
target_link_libraries(clutter_hull_bench PRIVATE clutter::internal PkgConfig::QHULL nlohmann_json::nlohmann_json clutter_warnings)
