# depth.truth (and, later, depth.sgbm / depth.onnx).
add_library(canopy_depth_core STATIC src/depth_model.cpp)
target_include_directories(canopy_depth_core PUBLIC include)

canopy_add_plugin(canopy_depth
  SOURCES plugin/truth_depth_component.cpp
  LINK canopy_depth_core canopy::msgs)
