add_subdirectory(cpp)

# The module's pytest suite, run with the Python the module was built for.
add_test(NAME python_module
         COMMAND ${Python_EXECUTABLE} -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(python_module PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1" TIMEOUT 300)
