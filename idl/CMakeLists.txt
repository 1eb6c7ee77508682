# The message catalog: every .idl under <pkg>/msg/ compiled by fastddsgen 2.3
# (-typeros2: C++ class pkg::msg::Type, DDS type pkg::msg::dds_::Type_; -cs: case
# sensitive, as ROS 2 has fields like `Pose pose`) into the
# canopy_msgs library, plus generated MessageTraits headers and the run-time
# catalog (YAML print/parse, validation) from idl/codegen/idl_codegen.py.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_program(FASTDDSGEN fastddsgen REQUIRED)

file(GLOB CANOPY_IDL_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/msg/*.idl)
set(CANOPY_IDL_FILES ${CANOPY_IDL_FILES} CACHE INTERNAL "")
set(gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
# One fastddsgen run for the whole catalog: each run starts a JVM and re-parses the
# included types, so one run per file cost 110 s of CPU in a fresh build, one for all
# 23 s. fastddsgen writes every type (no two packages share a type name) into one
# scratch folder; each type's four files are then copied to its <pkg>/msg/ folder.
set(tmp ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen)
set(generated_sources)
set(generated_files)
set(copy_commands)
set(type_names)
foreach(idl ${CANOPY_IDL_FILES})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${idl})
  get_filename_component(type ${idl} NAME_WE)
  get_filename_component(pkg_msg ${rel} DIRECTORY)
  if(${type} IN_LIST type_names)
    message(FATAL_ERROR "idl/${rel}: a second message type named ${type}; the one fastddsgen run writes "
                        "every type to one folder, so type names must differ across packages")
  endif()
  list(APPEND type_names ${type})
  set(own ${type}.h ${type}.cxx ${type}PubSubTypes.h ${type}PubSubTypes.cxx)
  list(TRANSFORM own PREPEND ${gen}/${pkg_msg}/ OUTPUT_VARIABLE outputs)
  list(TRANSFORM own PREPEND ${tmp}/ OUTPUT_VARIABLE scratch)
  list(APPEND generated_files ${outputs})
  list(APPEND copy_commands COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}/${pkg_msg}
       COMMAND ${CMAKE_COMMAND} -E copy ${scratch} ${gen}/${pkg_msg}/)
  list(APPEND generated_sources ${gen}/${pkg_msg}/${type}.cxx ${gen}/${pkg_msg}/${type}PubSubTypes.cxx)
endforeach()
add_custom_command(
  OUTPUT ${generated_files}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${tmp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${tmp}/preprocess
  COMMAND ${CMAKE_COMMAND} -E chdir ${tmp} ${FASTDDSGEN} -typeros2 -cs -replace -t ${tmp}/preprocess
          -I ${CMAKE_CURRENT_SOURCE_DIR} -d ${tmp} ${CANOPY_IDL_FILES} > ${tmp}.log
  ${copy_commands}
  DEPENDS ${CANOPY_IDL_FILES}
  COMMENT "fastddsgen: the message catalog"
  VERBATIM)

set(codegen ${CMAKE_CURRENT_SOURCE_DIR}/codegen/idl_codegen.py)
add_custom_command(
  OUTPUT ${gen}/catalog_registry.cpp ${gen}/include/canopy/msgs/all.hpp
  COMMAND ${Python3_EXECUTABLE} ${codegen} cpp ${gen} ${CMAKE_CURRENT_SOURCE_DIR} ${CANOPY_IDL_FILES}
  DEPENDS ${codegen} ${CANOPY_IDL_FILES}
  COMMENT "idl_codegen: traits headers and catalog"
  VERBATIM)

# The generated sources compiled a few dozen to a translation unit (a unity build):
# each includes the same Fast DDS headers, which dominated their compile time — 209 s
# of CPU one by one in a fresh build. Generated code: no warnings.
add_library(canopy_msgs_generated OBJECT ${generated_sources})
set_target_properties(canopy_msgs_generated PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 24
                                                       POSITION_INDEPENDENT_CODE ON)
target_compile_options(canopy_msgs_generated PRIVATE -w)
target_include_directories(canopy_msgs_generated PRIVATE ${gen})
target_link_libraries(canopy_msgs_generated PRIVATE fastcdr fastrtps)
add_library(canopy_msgs SHARED
  $<TARGET_OBJECTS:canopy_msgs_generated>
  ${gen}/catalog_registry.cpp
  src/image_view.cpp
  src/depth_frame.cpp
  src/stereo_frame.cpp
  src/transforms.cpp
  src/type_support.cpp)
add_library(canopy::msgs ALIAS canopy_msgs)
target_include_directories(canopy_msgs
  PUBLIC
    $<BUILD_INTERFACE:${gen}>
    $<BUILD_INTERFACE:${gen}/include>
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(canopy_msgs PUBLIC canopy::base fastcdr fastrtps Eigen3::Eigen PRIVATE yaml-cpp)
