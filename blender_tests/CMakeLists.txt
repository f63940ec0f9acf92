# Tests that run inside Blender itself, on the built module in the add-on folder.
add_test(NAME blender
         COMMAND ${CLUTTER_BLENDER} -b --factory-startup --python-exit-code 1
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run.py -- -q
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(blender PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1" TIMEOUT 900)
