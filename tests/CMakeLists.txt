add_subdirectory(cpp)

# The module's pytest suite, run with the Python the module was built for.
add_test(NAME python_module
         COMMAND ${Python_EXECUTABLE} -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(python_module PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1" TIMEOUT 300)
# The batch runner: manifest, worker and summary (a fake Blender), then Dask with real Blender.
add_test(NAME batch
         COMMAND ${Python_EXECUTABLE} -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/batch)
set_tests_properties(batch PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;CLUTTER_BLENDER=${CLUTTER_BLENDER}"
                     TIMEOUT 600)
# The formatting: C++ against .clang-format and Python against .flake8 (scripts/check_format.sh).
add_test(NAME format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_format.sh)
set_tests_properties(format PROPERTIES TIMEOUT 120)
