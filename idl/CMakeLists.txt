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
set(generated_sources)
foreach(idl ${CANOPY_IDL_FILES})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${idl})
  get_filename_component(type ${idl} NAME_WE)
  get_filename_component(pkg_msg ${rel} DIRECTORY)
  set(out ${gen}/${pkg_msg})
  string(REPLACE "/" "_" scratch ${pkg_msg}_${type})
  set(tmp ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen/${scratch})
  set(own ${type}.h ${type}.cxx ${type}PubSubTypes.h ${type}PubSubTypes.cxx)
  list(TRANSFORM own PREPEND ${out}/ OUTPUT_VARIABLE outputs)
  # fastddsgen also writes every included type next to the file's own four; run it
  # in a scratch folder and keep only its own outputs (no duplicates, no races).
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${tmp}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${tmp} ${out}
    # Each run with its own temporary folder (-t) and working folder: parallel runs
    # sharing them collided on the preprocessed file (an empty parse in a clean build).
    COMMAND ${CMAKE_COMMAND} -E make_directory ${tmp}/preprocess
    COMMAND ${CMAKE_COMMAND} -E chdir ${tmp} ${FASTDDSGEN} -typeros2 -cs -replace -t ${tmp}/preprocess
            -I ${CMAKE_CURRENT_SOURCE_DIR} -d ${tmp} ${idl} > ${tmp}.log
    COMMAND ${CMAKE_COMMAND} -E copy ${tmp}/${type}.h ${tmp}/${type}.cxx ${tmp}/${type}PubSubTypes.h
            ${tmp}/${type}PubSubTypes.cxx ${out}/
    DEPENDS ${idl}
    COMMENT "fastddsgen ${rel}"
    VERBATIM)
  list(APPEND generated_sources ${out}/${type}.cxx ${out}/${type}PubSubTypes.cxx)
endforeach()

set(codegen ${CMAKE_CURRENT_SOURCE_DIR}/codegen/idl_codegen.py)
add_custom_command(
  OUTPUT ${gen}/catalog_registry.cpp ${gen}/include/canopy/msgs/all.hpp
  COMMAND ${Python3_EXECUTABLE} ${codegen} cpp ${gen} ${CMAKE_CURRENT_SOURCE_DIR} ${CANOPY_IDL_FILES}
  DEPENDS ${codegen} ${CANOPY_IDL_FILES}
  COMMENT "idl_codegen: traits headers and catalog"
  VERBATIM)

set_source_files_properties(${generated_sources} PROPERTIES COMPILE_OPTIONS "-w")
add_library(canopy_msgs SHARED
  ${generated_sources}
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
