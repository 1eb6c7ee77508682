find_package(GTest REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
include(GoogleTest)

add_subdirectory(components)
add_subdirectory(interop)

# canopy_add_test(NAME LABEL SOURCES... [LINK ...]): one GoogleTest executable,
# its tests registered with ctest under LABEL (unit | integration | e2e).
function(canopy_add_test name label)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest_main canopy_test_support ${ARG_LINK})
  target_precompile_headers(${name} REUSE_FROM canopy_test_support)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} ${ARG_PROPERTIES} DISCOVERY_TIMEOUT 30)
endfunction()

add_library(canopy_test_support STATIC test_support.cpp)
target_include_directories(canopy_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(canopy_test_support PUBLIC canopy_framework_internals yaml-cpp GTest::gtest GTest::gmock
                      Eigen3::Eigen)
# What nearly every test file includes, parsed once for all test executables instead of
# once per file: a fresh build (what a new user waits for) spends most of its time in tests.
# GCC uses a precompiled header only where it was built with the same code model: the
# executables' -fPIE, not a library's -fPIC (this library is linked into executables only).
set_target_properties(canopy_test_support PROPERTIES POSITION_INDEPENDENT_CODE OFF)
target_compile_options(canopy_test_support PRIVATE -fPIE)
target_precompile_headers(canopy_test_support PRIVATE
  <gtest/gtest.h> <gmock/gmock.h> <Eigen/Core> <Eigen/Geometry>
  <algorithm> <array> <chrono> <cmath> <cstdint> <filesystem> <fstream> <functional> <map> <memory>
  <optional> <random> <sstream> <string> <thread> <vector>)
target_compile_definitions(canopy_test_support PUBLIC
  CANOPY_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CANOPY_BINARY="$<TARGET_FILE:canopy>"
  CANOPY_PLUGIN_DIR="${CANOPY_PLUGIN_OUTPUT_DIRECTORY}"
  CANOPY_TEST_PLUGIN_DIR="${CANOPY_TEST_PLUGIN_OUTPUT_DIRECTORY}"
  CANOPY_BAD_PLUGIN_DIR="${CMAKE_BINARY_DIR}/lib/canopy-bad"
  CANOPY_README_PLUGIN_DIR="${CMAKE_BINARY_DIR}/lib/canopy-readme")

canopy_add_test(framework_unit_tests unit SOURCES
  framework/callback_times_test.cpp
  framework/diagnostics_test.cpp
  framework/params_test.cpp
  framework/yaml_values_test.cpp
  framework/topic_test.cpp
  framework/graph_loader_test.cpp
  framework/time_test.cpp
  framework/lattice_key_test.cpp)

canopy_add_test(framework_integration_tests integration SOURCES
  framework/graph_builder_test.cpp
  framework/plugin_loader_test.cpp
  framework/lockstep_executor_test.cpp
  framework/threaded_executor_test.cpp
  framework/component_runtime_test.cpp
  framework/conformance_test.cpp
  framework/cli_test.cpp
  framework/readme_test.cpp
  framework/dds_test.cpp
  framework/dds_malformed_test.cpp
  LINK fastrtps canopy_dataset_core)
get_property(canopy_plugins GLOBAL PROPERTY CANOPY_PLUGINS)  # `canopy check` of every launch graph
add_dependencies(framework_integration_tests canopy ${canopy_plugins} canopy_test_components
                 canopy_not_a_plugin canopy_wrong_abi_plugin canopy_stale_plugin canopy_readme_example)

canopy_add_test(tools_integration_tests integration SOURCES tools/experiment_variants_test.cpp
                tools/experiment_density_test.cpp
                tools/diagnosis_test.cpp tools/loops_test.cpp)
add_dependencies(tools_integration_tests canopy ${canopy_plugins})
canopy_add_test(tools_e2e_tests e2e SOURCES tools/experiment_cluster_test.cpp)
add_dependencies(tools_e2e_tests canopy canopy-world ${canopy_plugins})

canopy_add_test(example_unit_tests unit SOURCES
  example/moving_average_test.cpp
  example/sample_csv_test.cpp
  example/signal_generator_test.cpp
  LINK canopy_example_core)

canopy_add_test(msgs_unit_tests unit SOURCES
  msgs/cdr_check_test.cpp
  msgs/depth_frame_test.cpp
  msgs/helpers_test.cpp
  msgs/transforms_test.cpp
  msgs/type_support_test.cpp
  LINK canopy::msgs yaml-cpp)

canopy_add_test(interop_tests interop SOURCES interop/interop_test.cpp)
add_dependencies(interop_tests canopy cyclone_peer)
target_compile_definitions(interop_tests PRIVATE
  CYCLONE_PEER="$<TARGET_FILE:cyclone_peer>"
  CYCLONE_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/interop/cyclonedds_localhost.xml")

canopy_add_test(rig_unit_tests unit SOURCES rig/rig_file_test.cpp rig/euroc_calibration_test.cpp
  LINK canopy_rig)

# The ROS 2 package's .msg files must match the IDL they are generated from.
file(GLOB canopy_msgs_idl ${CMAKE_SOURCE_DIR}/idl/canopy_msgs/msg/*.idl)
add_test(NAME RosMsgFilesMatchIdl
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/idl/codegen/idl_codegen.py check-msg
          ${CMAKE_SOURCE_DIR}/idl/ros2/canopy_msgs/msg ${CMAKE_SOURCE_DIR}/idl ${canopy_msgs_idl})
set_tests_properties(RosMsgFilesMatchIdl PROPERTIES LABELS unit)

# No component family includes another family's headers (shared pieces: components/rig).
add_test(NAME NoFamilyIncludesAnother
  COMMAND ${CMAKE_COMMAND} -DCOMPONENTS=${CMAKE_SOURCE_DIR}/components -P
          ${CMAKE_CURRENT_SOURCE_DIR}/family_includes_check.cmake)
set_tests_properties(NoFamilyIncludesAnother PROPERTIES LABELS unit)

canopy_add_test(sim_unit_tests unit SOURCES
  sim/failsafe_test.cpp
  sim/forest_test.cpp
  sim/quadrotor_test.cpp
  sim/simulator_test.cpp
  sim/world_test.cpp
  LINK canopy_sim_core)

add_executable(sim_bench bench/sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE canopy_sim_core)
set_target_properties(sim_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(sim_bench PRIVATE ${CMAKE_SOURCE_DIR}/framework/src)  # bench_statistics.hpp

canopy_add_test(sim_integration_tests integration SOURCES sim/forest_sim_component_test.cpp)
add_dependencies(sim_integration_tests canopy canopy_sim canopy_test_components)

canopy_add_test(estimator_unit_tests unit SOURCES estimator/reference_estimator_test.cpp
  LINK canopy_estimator_reference_core canopy_rig)
canopy_add_test(estimator_vio_unit_tests unit SOURCES
  estimator/so3_test.cpp
  estimator/imu_preintegration_test.cpp
  estimator/imu_initialisation_test.cpp
  estimator/cost_functions_test.cpp
  estimator/sliding_window_test.cpp
  estimator/stereo_frontend_test.cpp
  estimator/vocabulary_test.cpp
  estimator/keyframe_database_test.cpp
  estimator/loop_verification_test.cpp
  estimator/detection_consistency_test.cpp
  estimator/relative_pose_edge_test.cpp
  estimator/loop_correction_test.cpp
  estimator/pose_graph_test.cpp
  estimator/slam_backend_merge_test.cpp
  LINK canopy_estimator_vio_core canopy_sim_core)
target_include_directories(estimator_vio_unit_tests PRIVATE ${CMAKE_SOURCE_DIR}/components/estimator/src)

# Simulated stereo + IMU sequences and their evaluation, for the estimator's tests and bench.
add_library(canopy_vio_sequences STATIC estimator/simulated_sequence.cpp estimator/vio_evaluation.cpp)
target_include_directories(canopy_vio_sequences PUBLIC estimator)
target_link_libraries(canopy_vio_sequences PUBLIC canopy_estimator_vio_core canopy_sim_core canopy_eval_core canopy_dataset_core)
canopy_add_test(estimator_vio_integration_tests integration SOURCES
  estimator/visual_inertial_odometry_test.cpp
  estimator/euroc_vio_test.cpp
  estimator/loop_verification_euroc_test.cpp
  LINK canopy_vio_sequences canopy_dataset_core)
canopy_add_test(estimator_vio_e2e_tests e2e SOURCES estimator/vio_forest_flight_test.cpp
  estimator/slam_backend_test.cpp LINK canopy_vio_sequences)
add_dependencies(estimator_vio_e2e_tests canopy_default_vocabulary)
target_compile_definitions(estimator_vio_e2e_tests PRIVATE CANOPY_DEFAULT_VOCABULARY="${CANOPY_DEFAULT_VOCABULARY}")
canopy_add_test(estimator_vocabulary_tests integration SOURCES estimator/vocabulary_training_test.cpp
  estimator/place_recognition_test.cpp
  estimator/loop_closer_test.cpp
  LINK canopy_vocab_views canopy_vio_sequences)
add_dependencies(estimator_vocabulary_tests canopy-vocab canopy_default_vocabulary)
target_compile_definitions(estimator_vocabulary_tests PRIVATE CANOPY_VOCAB="$<TARGET_FILE:canopy-vocab>"
                           CANOPY_DEFAULT_VOCABULARY="${CANOPY_DEFAULT_VOCABULARY}")

add_executable(vio_bench bench/vio_bench.cpp)
target_link_libraries(vio_bench PRIVATE canopy_vio_sequences canopy_dataset_core)
set_target_properties(vio_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(vio_bench PRIVATE ${CMAKE_SOURCE_DIR}/framework/src)  # bench_statistics.hpp
target_compile_definitions(vio_bench PRIVATE CANOPY_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(slam_bench bench/slam_bench.cpp)
target_link_libraries(slam_bench PRIVATE canopy_vio_sequences)
set_target_properties(slam_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(slam_bench PRIVATE ${CMAKE_SOURCE_DIR}/framework/src)  # bench_statistics.hpp
add_dependencies(slam_bench canopy_default_vocabulary)
target_compile_definitions(slam_bench PRIVATE CANOPY_DEFAULT_VOCABULARY="${CANOPY_DEFAULT_VOCABULARY}")
add_executable(pose_graph_bench bench/pose_graph_bench.cpp)
target_link_libraries(pose_graph_bench PRIVATE canopy_vio_sequences)
set_target_properties(pose_graph_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(pose_graph_bench PRIVATE ${CMAKE_SOURCE_DIR}/framework/src)  # bench_statistics.hpp

canopy_add_test(depth_unit_tests unit SOURCES depth/depth_model_test.cpp depth/learned_stereo_test.cpp
  depth/stereo_matcher_test.cpp
  LINK canopy_depth_core canopy_sim_core)
add_dependencies(depth_unit_tests canopy-depth-eval)
target_compile_definitions(depth_unit_tests PRIVATE CANOPY_DEPTH_EVAL="$<TARGET_FILE:canopy-depth-eval>")

canopy_add_test(mpc_unit_tests unit SOURCES mpc/box_qp_test.cpp mpc/linear_mpc_test.cpp
  LINK canopy_mpc_core canopy_sim_core)

add_executable(tracking_bench bench/tracking_bench.cpp)
target_link_libraries(tracking_bench PRIVATE canopy_mpc_core canopy_sim_core)
set_target_properties(tracking_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(tracking_bench PRIVATE ${CMAKE_SOURCE_DIR}/framework/src)  # bench_statistics.hpp

canopy_add_test(mpc_integration_tests integration SOURCES mpc/controller_component_test.cpp LINK Eigen3::Eigen)
add_dependencies(mpc_integration_tests canopy canopy_sim canopy_mpc canopy_estimator_reference canopy_test_components)

find_package(octomap REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core)
canopy_add_test(submapper_unit_tests unit SOURCES submapper/submap_collection_test.cpp submapper/submap_mesh_test.cpp
  submapper/frame_carving_test.cpp submapper/batch_octree_test.cpp
  LINK canopy_submapper_core canopy_sim_core ${OCTOMAP_LIBRARIES})
target_include_directories(submapper_unit_tests SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_include_directories(submapper_unit_tests PRIVATE ${CMAKE_SOURCE_DIR}/components/submapper/src)

add_executable(submapper_bench bench/submapper_bench.cpp)
target_link_libraries(submapper_bench PRIVATE canopy_submapper_core canopy_sim_core)
set_target_properties(submapper_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(submapper_bench PRIVATE ${CMAKE_SOURCE_DIR}/framework/src)  # bench_statistics.hpp

canopy_add_test(submapper_integration_tests integration SOURCES submapper/submapper_component_test.cpp)
add_dependencies(submapper_integration_tests canopy canopy_sim canopy_submapper canopy_depth canopy_estimator_reference
                 canopy_test_components)

find_package(ompl REQUIRED)
add_library(canopy_planner_test_maps STATIC planner/planner_test_maps.cpp)
target_link_libraries(canopy_planner_test_maps PUBLIC canopy_planner_core canopy_submapper_core canopy_sim_core)
canopy_add_test(planner_unit_tests unit SOURCES
  planner/ball_dilation_test.cpp
  planner/covisibility_test.cpp
  planner/free_space_grid_test.cpp
  planner/octomap_leaves_test.cpp
  planner/path_planner_test.cpp
  planner/reachability_flood_test.cpp
  planner/replanner_test.cpp
  planner/submap_space_test.cpp
  planner/trajectory_generator_test.cpp
  LINK canopy_planner_test_maps ${OCTOMAP_LIBRARIES})
target_include_directories(planner_unit_tests SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_include_directories(planner_unit_tests PRIVATE ${CMAKE_SOURCE_DIR}/components/planner/src)

canopy_add_test(mission_unit_tests unit SOURCES mission/mission_test.cpp LINK canopy_mission_core)
canopy_add_test(recorder_unit_tests unit SOURCES
  recorder/tum_trajectory_test.cpp
  recorder/reference_sampler_test.cpp
  recorder/flight_statistics_test.cpp
  recorder/keyframe_trajectory_test.cpp
  LINK canopy_recorder_core)

canopy_add_test(forest_mission_tests e2e SOURCES e2e/forest_mission_test.cpp)
add_dependencies(forest_mission_tests canopy canopy-eval canopy_sim canopy_depth canopy_estimator_reference
                 canopy_submapper canopy_planner canopy_anchor canopy_mpc canopy_mission canopy_recorder)
canopy_add_test(euroc_recording_tests e2e SOURCES e2e/euroc_recording_test.cpp)
add_dependencies(euroc_recording_tests canopy canopy-eval canopy_sim canopy_depth canopy_estimator_reference
                 canopy_estimator_vislam canopy_dataset canopy_submapper canopy_planner canopy_anchor canopy_mpc
                 canopy_mission canopy_recorder)
canopy_add_test(forest_slam_flight_tests e2e SOURCES e2e/forest_slam_flight_test.cpp)
add_dependencies(forest_slam_flight_tests canopy canopy_sim canopy_depth canopy_estimator_vislam
                 canopy_default_vocabulary canopy_submapper canopy_planner canopy_anchor canopy_mpc
                 canopy_mission canopy_recorder canopy_test_components)

# On the wall clock: alone, so that parallel tests do not starve it.
canopy_add_test(forest_two_process_tests e2e SOURCES e2e/forest_two_process_test.cpp PROPERTIES RUN_SERIAL TRUE)
add_dependencies(forest_two_process_tests canopy canopy_sim canopy_depth canopy_estimator_reference
                 canopy_submapper canopy_planner canopy_anchor canopy_mpc canopy_mission canopy_recorder)

canopy_add_test(planner_integration_tests integration SOURCES planner/planner_component_test.cpp)
add_dependencies(planner_integration_tests canopy canopy_planner canopy_example canopy_test_components)

canopy_add_test(closed_loop_tests e2e SOURCES planner/closed_loop_test.cpp)
add_dependencies(closed_loop_tests canopy canopy_sim canopy_depth canopy_estimator_reference canopy_submapper
                 canopy_planner canopy_anchor canopy_mpc canopy_mission canopy_test_components)

add_executable(planner_bench bench/planner_bench.cpp)
target_link_libraries(planner_bench PRIVATE canopy_planner_core canopy_sim_core canopy_submapper_core)
set_target_properties(planner_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(planner_bench PRIVATE ${CMAKE_SOURCE_DIR}/framework/src)  # bench_statistics.hpp

add_executable(closed_loop_bench bench/closed_loop_bench.cpp)
target_link_libraries(closed_loop_bench PRIVATE canopy_sim_core)
set_target_properties(closed_loop_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(closed_loop_bench PRIVATE ${CMAKE_SOURCE_DIR}/framework/src)  # bench_statistics.hpp
target_compile_definitions(closed_loop_bench PRIVATE
  CANOPY_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CANOPY_BINARY="$<TARGET_FILE:canopy>"
  CANOPY_TEST_PLUGIN_DIR="${CANOPY_TEST_PLUGIN_OUTPUT_DIRECTORY}")
add_dependencies(closed_loop_bench canopy canopy_sim canopy_depth canopy_estimator_reference canopy_submapper
                 canopy_planner canopy_mpc canopy_mission canopy_test_components)

canopy_add_test(anchor_unit_tests unit SOURCES anchor/quaternion_average_test.cpp anchor/trajectory_anchor_test.cpp
  LINK canopy_anchor_core)

add_executable(anchor_bench bench/anchor_bench.cpp)
target_link_libraries(anchor_bench PRIVATE canopy_anchor_core)
set_target_properties(anchor_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(anchor_bench PRIVATE ${CMAKE_SOURCE_DIR}/framework/src)  # bench_statistics.hpp

add_executable(depth_bench bench/depth_bench.cpp)
target_link_libraries(depth_bench PRIVATE canopy_depth_core canopy_sim_core opencv_core)
set_target_properties(depth_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(depth_bench PRIVATE ${CMAKE_SOURCE_DIR}/framework/src)  # bench_statistics.hpp
target_include_directories(depth_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

canopy_add_test(depth_integration_tests integration SOURCES depth/sgbm_depth_component_test.cpp)
add_dependencies(depth_integration_tests canopy canopy_sim canopy_depth canopy_estimator_reference canopy_submapper
                 canopy_test_components)

canopy_add_test(eval_unit_tests unit SOURCES eval/mesh_test.cpp eval/trajectory_test.cpp LINK canopy_eval_core)
add_dependencies(eval_unit_tests canopy-eval)
target_compile_definitions(eval_unit_tests PRIVATE CANOPY_EVAL="$<TARGET_FILE:canopy-eval>")

canopy_add_test(dataset_unit_tests unit SOURCES dataset/euroc_test.cpp dataset/euroc_writer_test.cpp
  LINK canopy_dataset_core canopy_estimator_vio_core)
canopy_add_test(dataset_integration_tests integration SOURCES dataset/euroc_graph_test.cpp)
add_dependencies(dataset_integration_tests canopy canopy-eval canopy_dataset canopy_estimator_vislam canopy_recorder)
