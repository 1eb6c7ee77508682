# estimator.truth and estimator.drift: reference estimators built from ground truth.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(canopy_estimator_reference_core STATIC src/reference_estimator.cpp)
target_include_directories(canopy_estimator_reference_core PUBLIC include)
target_link_libraries(canopy_estimator_reference_core PUBLIC Eigen3::Eigen)

canopy_add_plugin(canopy_estimator_reference
  SOURCES plugin/reference_estimator_component.cpp
  LINK canopy_estimator_reference_core canopy::msgs)
