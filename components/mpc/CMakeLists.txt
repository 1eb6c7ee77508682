# mpc.linear (Tzoumanikas et al. 2019) and control.geometric (Lee et al. 2010).
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(canopy_mpc_core STATIC
  src/box_qp.cpp
  src/geometric_controller.cpp
  src/linear_mpc.cpp
  src/reference_trajectory.cpp)
target_include_directories(canopy_mpc_core PUBLIC include)
target_link_libraries(canopy_mpc_core PUBLIC Eigen3::Eigen)

canopy_add_plugin(canopy_mpc
  SOURCES plugin/controller_component.cpp
  LINK canopy_mpc_core canopy::msgs)
