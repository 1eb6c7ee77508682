# Interoperability with an independent DDS implementation: a Cyclone DDS program
# built from Canopy's IDL (rewritten to ROS 2's DDS type names, compiled by idlc).
enable_language(C)
find_package(CycloneDDS REQUIRED)
find_program(CYCLONE_IDLC idlc REQUIRED)

set(cyclone_idl ${CMAKE_CURRENT_BINARY_DIR}/idl)
set(cyclone_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(types
  builtin_interfaces/msg/Time std_msgs/msg/Header std_msgs/msg/String
  geometry_msgs/msg/Point geometry_msgs/msg/Quaternion geometry_msgs/msg/Vector3 geometry_msgs/msg/Pose
  geometry_msgs/msg/PoseWithCovariance geometry_msgs/msg/Twist geometry_msgs/msg/TwistWithCovariance
  sensor_msgs/msg/Imu nav_msgs/msg/Odometry)
set(idl_files)
set(c_sources)
foreach(type ${types})
  list(APPEND idl_files ${cyclone_idl}/${type}.idl)
  list(APPEND c_sources ${cyclone_gen}/${type}.c)
endforeach()
add_custom_command(
  OUTPUT ${idl_files}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/idl/codegen/idl_codegen.py cyclone ${cyclone_idl}
          ${CMAKE_SOURCE_DIR}/idl ${CANOPY_IDL_FILES}
  DEPENDS ${CMAKE_SOURCE_DIR}/idl/codegen/idl_codegen.py ${CANOPY_IDL_FILES}
  COMMENT "idl_codegen: ROS 2-named IDL for Cyclone"
  VERBATIM)
foreach(type ${types})
  get_filename_component(dir ${type} DIRECTORY)
  add_custom_command(
    OUTPUT ${cyclone_gen}/${type}.c ${cyclone_gen}/${type}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cyclone_gen}/${dir}
    COMMAND ${CYCLONE_IDLC} -x final -f case-sensitive -I ${cyclone_idl} -b ${cyclone_idl} -o ${cyclone_gen}
            ${cyclone_idl}/${type}.idl
    DEPENDS ${cyclone_idl}/${type}.idl
    COMMENT "idlc ${type}"
    VERBATIM)
endforeach()

add_executable(cyclone_peer cyclone_peer.c ${c_sources})
target_include_directories(cyclone_peer PRIVATE ${cyclone_gen})
target_link_libraries(cyclone_peer PRIVATE CycloneDDS::ddsc)
set_target_properties(cyclone_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
set(CYCLONE_PEER $<TARGET_FILE:cyclone_peer> PARENT_SCOPE)
