# The sensor rig, shared by every family that needs it (not a component): rig files
# (configs/rigs/), EuRoC calibrations and their stereo rectification.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)
add_library(canopy_rig STATIC src/euroc_calibration.cpp src/stereo_rectifier.cpp src/rig_file.cpp src/yaml_section.cpp)
target_include_directories(canopy_rig PUBLIC include)
target_link_libraries(canopy_rig PUBLIC Eigen3::Eigen PRIVATE ${OpenCV_LIBS} yaml-cpp)
set_target_properties(canopy_rig PROPERTIES POSITION_INDEPENDENT_CODE ON)
