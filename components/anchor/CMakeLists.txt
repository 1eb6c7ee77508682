# anchor.none | anchor.rigid | anchor.elastic: trajectory anchoring through re-estimation.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(canopy_anchor_core STATIC src/quaternion_average.cpp src/trajectory_anchor.cpp)
target_include_directories(canopy_anchor_core PUBLIC include)
target_link_libraries(canopy_anchor_core PUBLIC Eigen3::Eigen)

canopy_add_plugin(canopy_anchor
  SOURCES plugin/anchor_component.cpp
  LINK canopy_anchor_core canopy::msgs)
