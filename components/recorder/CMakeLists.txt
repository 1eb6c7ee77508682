# recorder.*: what a run leaves behind for evaluation (trajectories, flight statistics).
canopy_add_component_family(recorder
  CORE src/tum_trajectory.cpp src/reference_sampler.cpp src/flight_statistics.cpp src/keyframe_trajectory.cpp
  PLUGIN plugin/flight_recorder_component.cpp)
