# depth.truth, depth.sgbm and depth.onnx (OpenCV headers stay in src/).
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d imgcodecs ximgproc dnn)
add_library(canopy_depth_core STATIC
  src/depth_model.cpp
  src/disparity_metrics.cpp
  src/learned_stereo.cpp
  src/stereo_matcher.cpp)
target_include_directories(canopy_depth_core PUBLIC include)
target_include_directories(canopy_depth_core SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(canopy_depth_core PUBLIC canopy::base PRIVATE opencv_core opencv_imgproc opencv_calib3d opencv_ximgproc opencv_dnn)

canopy_add_plugin(canopy_depth
  SOURCES plugin/truth_depth_component.cpp plugin/sgbm_depth_component.cpp plugin/onnx_depth_component.cpp
          plugin/stereo_frame_view.cpp
  LINK canopy_depth_core canopy::msgs)

# canopy-depth-eval: any stereo pair with ground truth → Middlebury-style metrics (JSON).
add_executable(canopy-depth-eval tools/depth_eval.cpp)
target_include_directories(canopy-depth-eval SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(canopy-depth-eval PRIVATE canopy_depth_core opencv_core opencv_imgcodecs opencv_imgproc)
