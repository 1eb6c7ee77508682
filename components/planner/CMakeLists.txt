# planner.ompl: planning over keyframe-anchored submaps (OMPL and OctoMap headers stay in src/).
find_package(octomap REQUIRED)
find_package(ompl REQUIRED)
canopy_add_component_family(planner
  CORE src/covisibility.cpp src/free_space_grid.cpp src/path_planner.cpp src/reachability_flood.cpp
       src/replanner.cpp src/submap_space.cpp
       src/trajectory_generator.cpp
  CORE_PRIVATE_INCLUDES ${OCTOMAP_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS}
  CORE_PRIVATE_LINK ${OCTOMAP_LIBRARIES} ${OMPL_LIBRARIES}
  PLUGIN plugin/planner_component.cpp)
