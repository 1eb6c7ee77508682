# estimator.truth and estimator.drift: reference estimators built from ground truth.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(canopy_estimator_reference_core STATIC src/reference_estimator.cpp)
target_include_directories(canopy_estimator_reference_core PUBLIC include)
target_link_libraries(canopy_estimator_reference_core PUBLIC Eigen3::Eigen canopy::base)

canopy_add_plugin(canopy_estimator_reference
  SOURCES plugin/reference_estimator_component.cpp
  LINK canopy_estimator_reference_core canopy::msgs)

# estimator.vislam: the stereo visual-inertial estimator (OKVIS2-like). Ceres is a static
# library in Debian: it is linked into this core and, through it, one plugin only.
find_package(Ceres REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d calib3d)
add_library(canopy_estimator_vio_core STATIC
  src/vio/so3.cpp
  src/vio/imu_preintegration.cpp
  src/vio/stereo_frontend.cpp
  src/vio/imu_initialisation.cpp
  src/vio/sliding_window.cpp
  src/vio/visual_inertial_odometry.cpp
  src/slam/vocabulary.cpp
  src/slam/keyframe_database.cpp
  src/slam/loop_verification.cpp
  src/slam/loop_correction.cpp
  src/slam/detection_consistency.cpp
  src/slam/loop_closer.cpp
  src/slam/relative_pose_edge.cpp
  src/slam/pose_graph.cpp
  src/slam/slam_backend.cpp)
target_include_directories(canopy_estimator_vio_core PUBLIC include PRIVATE src)
target_link_libraries(canopy_estimator_vio_core PUBLIC Eigen3::Eigen canopy::base Ceres::ceres PRIVATE ${OpenCV_LIBS})
set_target_properties(canopy_estimator_vio_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

canopy_add_plugin(canopy_estimator_vislam
  SOURCES plugin/vislam_component.cpp
  LINK canopy_estimator_vio_core canopy_rig canopy::msgs)
target_compile_definitions(canopy_estimator_vislam PRIVATE CANOPY_DEFAULT_VOCABULARY="${CANOPY_DEFAULT_VOCABULARY}")
add_dependencies(canopy_estimator_vislam canopy_default_vocabulary)  # mode slam's default
