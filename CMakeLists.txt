cmake_minimum_required(VERSION 3.25)
project(canopy VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: robotics code is measured, and Debug timings mislead.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()
find_program(MOLD_PROGRAM mold)
if(MOLD_PROGRAM)
  add_link_options(-fuse-ld=mold)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
# GCC 12 reports false -Wrestrict in inlined std::string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()

# One output layout for everything: executables in bin/, libraries in lib/,
# component plugins in lib/canopy/ (the host's default plugin path).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CANOPY_PLUGIN_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/canopy)
set(CANOPY_TEST_PLUGIN_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/canopy-test)
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)

find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

include(framework/cmake/CanopyPlugin.cmake)
include(framework/cmake/CanopyFamily.cmake)

# The place-recognition vocabulary the build trains (tools/vocab) and estimator.vislam loads.
set(CANOPY_DEFAULT_VOCABULARY ${CMAKE_BINARY_DIR}/share/canopy/forest_orb.voc)
add_subdirectory(framework/base)
add_subdirectory(idl)
add_subdirectory(framework)
add_subdirectory(components)
add_subdirectory(tools/eval)
add_subdirectory(tools/vocab)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
