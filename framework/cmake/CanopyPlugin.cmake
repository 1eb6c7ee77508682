# canopy_add_plugin(NAME SOURCES ... [LINK ...] [OUTPUT_DIRECTORY dir])
#
# Builds a component plugin: a shared library with exactly one exported entry
# point (canopy_plugin_entry, compiled in from plugin_entry.cpp) that hands the
# host the factories registered with CANOPY_REGISTER_COMPONENT in SOURCES.
function(canopy_add_plugin name)
  cmake_parse_arguments(ARG "" "OUTPUT_DIRECTORY" "SOURCES;LINK" ${ARGN})
  if(NOT ARG_OUTPUT_DIRECTORY)
    set(ARG_OUTPUT_DIRECTORY ${CANOPY_PLUGIN_OUTPUT_DIRECTORY})
  endif()
  add_library(${name} MODULE ${ARG_SOURCES} ${CANOPY_PLUGIN_ENTRY_SOURCE})
  set_property(GLOBAL APPEND PROPERTY CANOPY_PLUGINS ${name})  # e.g. for tests that load every graph
  target_link_libraries(${name} PRIVATE canopy::framework ${ARG_LINK})
  set_target_properties(${name} PROPERTIES
    PREFIX "lib"
    LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    BUILD_RPATH "$ORIGIN/..")
endfunction()
