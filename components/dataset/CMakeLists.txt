# dataset.euroc: plays EuRoC ASL folders (rectified stereo, IMU, ground truth).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(canopy_dataset_core STATIC src/euroc_reader.cpp src/euroc_writer.cpp)
target_include_directories(canopy_dataset_core PUBLIC include)
target_link_libraries(canopy_dataset_core PUBLIC Eigen3::Eigen canopy_rig PRIVATE ${OpenCV_LIBS})
set_target_properties(canopy_dataset_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

canopy_add_plugin(canopy_dataset
  SOURCES plugin/euroc_dataset_component.cpp plugin/euroc_recorder_component.cpp
  LINK canopy_dataset_core canopy::msgs)
