# planner.ompl: planning over keyframe-anchored submaps (OMPL and OctoMap headers stay in src/).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(octomap REQUIRED)
find_package(ompl REQUIRED)
add_library(canopy_planner_core STATIC
  src/covisibility.cpp
  src/free_space_grid.cpp
  src/path_planner.cpp
  src/replanner.cpp
  src/submap_space.cpp
  src/trajectory_generator.cpp)
target_include_directories(canopy_planner_core PUBLIC include)
target_include_directories(canopy_planner_core SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})
target_link_libraries(canopy_planner_core PUBLIC Eigen3::Eigen PRIVATE ${OCTOMAP_LIBRARIES} ${OMPL_LIBRARIES})

canopy_add_plugin(canopy_planner
  SOURCES plugin/planner_component.cpp
  LINK canopy_planner_core canopy::msgs)
