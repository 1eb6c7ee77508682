# A tiny signal-processing family that exercises the framework end to end: a
# seeded signal source (can own the sim clock), a moving-average filter, a CSV recorder.
# The template for a new family (README, "Adding a component family").
canopy_add_component_family(example
  CORE src/moving_average.cpp src/sample_csv.cpp src/signal_generator.cpp
  PLUGIN plugin/moving_average_component.cpp plugin/recorder_component.cpp plugin/signal_component.cpp
  PLUGIN_LINK canopy_example_messages)

# Sample <-> canopy_msgs/msg/ScalarStamped, for plugins of this family (and tests).
add_library(canopy_example_messages INTERFACE)
target_include_directories(canopy_example_messages INTERFACE plugin)
target_link_libraries(canopy_example_messages INTERFACE canopy_example_core canopy::framework canopy::msgs)
