# submapper.octomap: keyframe-anchored OctoMap submaps (OctoMap headers stay in src/).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(octomap REQUIRED)
add_library(canopy_submapper_core STATIC src/submap_collection.cpp)
target_include_directories(canopy_submapper_core PUBLIC include)
target_include_directories(canopy_submapper_core SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(canopy_submapper_core PUBLIC Eigen3::Eigen PRIVATE ${OCTOMAP_LIBRARIES})

canopy_add_plugin(canopy_submapper
  SOURCES plugin/submapper_component.cpp
  LINK canopy_submapper_core canopy::msgs)
