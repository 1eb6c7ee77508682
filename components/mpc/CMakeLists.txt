# mpc.linear (Tzoumanikas et al. 2019) and control.geometric (Lee et al. 2010).
canopy_add_component_family(mpc
  CORE src/box_qp.cpp src/geometric_controller.cpp src/linear_mpc.cpp src/reference_trajectory.cpp
  PLUGIN plugin/controller_component.cpp)
