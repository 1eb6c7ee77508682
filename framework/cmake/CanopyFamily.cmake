# canopy_add_component_family(NAME
#     CORE src/….cpp …                 the algorithm core: plain C++, headers in include/
#     [CORE_LINK …]                     its public dependencies (Eigen and canopy::base always)
#     [CORE_PRIVATE_LINK …]             dependencies its headers do not show (OMPL, OctoMap, …)
#     [CORE_PRIVATE_INCLUDES …]         their include folders (as system headers)
#     PLUGIN plugin/…_component.cpp …   the thin adapters registered with the host
#     [PLUGIN_LINK …])                  what the adapters need besides the core and the messages
#
# A component family in one call: the static core canopy_NAME_core and the plugin
# canopy_NAME (lib/canopy/libcanopy_NAME.so). Its tests go in tests/NAME/, one file per
# core source, registered with canopy_add_test(NAME_unit_tests unit … LINK canopy_NAME_core).
function(canopy_add_component_family name)
  cmake_parse_arguments(ARG "" "" "CORE;CORE_LINK;CORE_PRIVATE_LINK;CORE_PRIVATE_INCLUDES;PLUGIN;PLUGIN_LINK"
                        ${ARGN})
  if(NOT ARG_CORE OR NOT ARG_PLUGIN)
    message(FATAL_ERROR "canopy_add_component_family(${name}): needs CORE sources and PLUGIN sources")
  endif()
  find_package(Eigen3 REQUIRED NO_MODULE)
  add_library(canopy_${name}_core STATIC ${ARG_CORE})
  target_include_directories(canopy_${name}_core PUBLIC include)
  if(ARG_CORE_PRIVATE_INCLUDES)
    target_include_directories(canopy_${name}_core SYSTEM PRIVATE ${ARG_CORE_PRIVATE_INCLUDES})
  endif()
  # canopy::base for the options structs' field lists (canopy/fields.hpp, header-only).
  target_link_libraries(canopy_${name}_core PUBLIC Eigen3::Eigen canopy::base ${ARG_CORE_LINK} PRIVATE ${ARG_CORE_PRIVATE_LINK})
  canopy_add_plugin(canopy_${name} SOURCES ${ARG_PLUGIN} LINK canopy_${name}_core canopy::msgs ${ARG_PLUGIN_LINK})
endfunction()
