# planner.ompl: planning over keyframe-anchored submaps (OMPL headers stay in src/; the
# submaps' OctoMap stream is read without OctoMap).
find_package(ompl REQUIRED)
canopy_add_component_family(planner
  CORE src/ball_dilation.cpp src/covisibility.cpp src/free_space_grid.cpp src/octomap_leaves.cpp
       src/path_planner.cpp src/reachability_flood.cpp src/replanner.cpp src/submap_space.cpp
       src/trajectory_generator.cpp
  CORE_PRIVATE_INCLUDES ${OMPL_INCLUDE_DIRS}
  CORE_PRIVATE_LINK ${OMPL_LIBRARIES}
  PLUGIN plugin/planner_component.cpp)
