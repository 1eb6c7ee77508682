# recorder.*: what a run leaves behind for evaluation (trajectories, flight statistics).
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(canopy_recorder_core STATIC src/tum_trajectory.cpp src/reference_sampler.cpp src/flight_statistics.cpp)
target_include_directories(canopy_recorder_core PUBLIC include)
target_link_libraries(canopy_recorder_core PUBLIC Eigen3::Eigen)

canopy_add_plugin(canopy_recorder
  SOURCES plugin/flight_recorder_component.cpp
  LINK canopy_recorder_core canopy::msgs)
