# Components that exist only to test the framework (kept out of the plugin path
# of real runs: they load from lib/canopy-test).
canopy_add_plugin(canopy_test_components
  SOURCES test_components.cpp
  LINK canopy_example_messages
  OUTPUT_DIRECTORY ${CANOPY_TEST_PLUGIN_OUTPUT_DIRECTORY})

# The README's "write a component" example, compiled as it is printed there.
canopy_add_plugin(canopy_readme_example
  SOURCES readme_example_component.cpp
  LINK canopy::msgs
  OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/canopy-readme)

# Libraries the plugin loader must refuse, each in its own folder.
add_library(canopy_not_a_plugin MODULE not_a_plugin.cpp)
set_target_properties(canopy_not_a_plugin PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/canopy-bad/no-entry)
add_library(canopy_wrong_abi_plugin MODULE wrong_abi_plugin.cpp)
target_link_libraries(canopy_wrong_abi_plugin PRIVATE canopy::framework)
set_target_properties(canopy_wrong_abi_plugin PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/canopy-bad/wrong-abi)
add_library(canopy_stale_plugin MODULE stale_plugin.cpp)
target_link_libraries(canopy_stale_plugin PRIVATE canopy::framework)
set_target_properties(canopy_stale_plugin PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/canopy-bad/stale)
