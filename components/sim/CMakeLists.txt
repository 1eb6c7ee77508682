# sim.forest: the forest world, quadrotor, IMU and stereo camera that close the loop.
find_package(Eigen3 REQUIRED NO_MODULE)

add_library(canopy_sim_core STATIC
  src/forest.cpp
  src/imu.cpp
  src/quadrotor.cpp
  src/stereo_camera.cpp
  src/texture.cpp
  src/world.cpp)
target_include_directories(canopy_sim_core PUBLIC include)
target_link_libraries(canopy_sim_core PUBLIC Eigen3::Eigen)
