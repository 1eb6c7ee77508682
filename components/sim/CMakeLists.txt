# sim.forest: the forest world, quadrotor, IMU and stereo camera that close the loop.
find_package(Eigen3 REQUIRED NO_MODULE)

add_library(canopy_sim_core STATIC
  src/failsafe.cpp
  src/forest.cpp
  src/imu.cpp
  src/quadrotor.cpp
  src/simulator.cpp
  src/stereo_camera.cpp
  src/texture.cpp
  src/world.cpp)
target_include_directories(canopy_sim_core PUBLIC include)
target_link_libraries(canopy_sim_core PUBLIC Eigen3::Eigen canopy::base canopy_rig)

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(canopy-world tools/canopy_world.cpp)
target_link_libraries(canopy-world PRIVATE canopy_sim_core opencv_core opencv_imgproc opencv_imgcodecs)

canopy_add_plugin(canopy_sim
  SOURCES plugin/forest_sim_component.cpp plugin/sim_messages.cpp
  LINK canopy_sim_core canopy::msgs)
