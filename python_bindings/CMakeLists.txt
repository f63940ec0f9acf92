pybind11_add_module(clutter_native MODULE module.cpp convert.cpp bind_analysis.cpp bind_visibility.cpp
                    bind_allocation.cpp bind_placement.cpp bind_defaults.cpp bind_rules.cpp)
target_link_libraries(clutter_native PRIVATE clutter::internal clutter_warnings)
target_compile_definitions(clutter_native PRIVATE CLUTTER_VERSION="${PROJECT_VERSION}")
# The add-on loads the module from its own folder.
set(CLUTTER_ADDON_DIR "${PROJECT_SOURCE_DIR}/addon/clutter_panel")
set_target_properties(clutter_native PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${CLUTTER_ADDON_DIR}")
add_custom_command(TARGET clutter_native POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different "${CMAKE_CURRENT_SOURCE_DIR}/clutter_native.pyi"
          "${CLUTTER_ADDON_DIR}/clutter_native.pyi")
