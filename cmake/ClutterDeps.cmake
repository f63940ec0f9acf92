# Every external dependency is found here, and only here.
find_package(Threads REQUIRED)
find_package(embree 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

# GAlib ships neither CMake config nor pkg-config file. Wrap it in our own target; its headers
# declare a catch-all operator!=, so only one translation unit of the core may include them.
find_path(GALIB_INCLUDE_DIR ga/ga.h REQUIRED)
find_library(GALIB_LIBRARY NAMES ga REQUIRED)
add_library(clutter_galib INTERFACE)
target_include_directories(clutter_galib SYSTEM INTERFACE ${GALIB_INCLUDE_DIR})
target_link_libraries(clutter_galib INTERFACE ${GALIB_LIBRARY})

if(CLUTTER_PYTHON)
  # Blender runs the system Python; build against the same one (-DPython_EXECUTABLE=/usr/bin/python3).
  find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 CONFIG REQUIRED)
endif()
if(CLUTTER_TEST)
  find_package(GTest REQUIRED)
endif()
if(CLUTTER_BENCH)
  find_package(benchmark REQUIRED)
  # Only the hull benchmark, which measures our 3D hull against qhull's.
  pkg_check_modules(QHULL REQUIRED IMPORTED_TARGET qhull_r)
  find_package(nlohmann_json 3 REQUIRED)
endif()

add_library(clutter_warnings INTERFACE)
target_compile_options(clutter_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${CLUTTER_WERROR}>:-Werror>)
