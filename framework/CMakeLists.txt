# The host library every component links, and the `canopy` executable (with the
# transport benchmarks, which only the CLI runs).
add_library(canopy_framework SHARED
  src/callback_times.cpp
  src/component_runtime.cpp
  src/context.cpp
  src/dds/bridge.cpp
  src/dds/dds_settings.cpp
  src/dds/participant.cpp
  src/dds/sample_taker.cpp
  src/dds/topic_tools.cpp
  src/diagnostics.cpp
  src/graph_builder.cpp
  src/graph_loader.cpp
  src/host.cpp
  src/job_pool.cpp
  src/executor.cpp
  src/lockstep_executor.cpp
  src/log_output.cpp
  src/params.cpp
  src/plugin_loader.cpp
  src/ports.cpp
  src/registry.cpp
  src/threaded_executor.cpp
  src/topic.cpp
  src/yaml_values.cpp
)
add_library(canopy::framework ALIAS canopy_framework)
target_include_directories(canopy_framework
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  # Internal headers: the framework itself, its CLI and its tests (canopy_framework_internals).
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(canopy_framework PRIVATE yaml-cpp fastrtps PUBLIC canopy::msgs Threads::Threads ${CMAKE_DL_LIBS})
set_target_properties(canopy_framework PROPERTIES OUTPUT_NAME canopy)

# The digest of the headers every plugin compiles against (framework, base, messages):
# the plugin loader refuses a plugin built against other headers (a stale build, a half
# finished one) with the reason, instead of crashing inside it.
file(GLOB_RECURSE digest_inputs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp
     ${CMAKE_CURRENT_SOURCE_DIR}/base/include/*.hpp ${CMAKE_SOURCE_DIR}/idl/*.hpp ${CMAKE_SOURCE_DIR}/idl/*.idl)
set(digest_header ${CMAKE_CURRENT_BINARY_DIR}/generated/canopy/framework_digest.hpp)
add_custom_command(OUTPUT ${digest_header}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${digest_header} "-DINPUTS=${digest_inputs}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/framework_digest.cmake
  DEPENDS ${digest_inputs} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/framework_digest.cmake
  COMMENT "Digest of the framework's headers" VERBATIM)
add_custom_target(canopy_framework_digest DEPENDS ${digest_header})
add_dependencies(canopy_framework canopy_framework_digest)
target_include_directories(canopy_framework PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)

# The framework with its internal headers, for its CLI and tests only (never for components).
add_library(canopy_framework_internals INTERFACE)
target_include_directories(canopy_framework_internals INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(canopy_framework_internals INTERFACE canopy_framework)

# Compiled into every plugin by canopy_add_plugin.
set(CANOPY_PLUGIN_ENTRY_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/plugin_entry.cpp CACHE INTERNAL "")

add_executable(canopy
  cli/main.cpp
  cli/cli_common.cpp
  cli/command_line.cpp
  cli/signals.cpp
  cli/commands.cpp
  cli/describe.cpp
  cli/launch.cpp
  cli/topic_commands.cpp
  cli/transport_bench.cpp
  cli/dds_transport_bench.cpp
)
target_link_libraries(canopy PRIVATE canopy_framework_internals yaml-cpp fastrtps)
set_target_properties(canopy PROPERTIES BUILD_RPATH "$ORIGIN/../lib")
