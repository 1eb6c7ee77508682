# submapper.octomap: keyframe-anchored OctoMap submaps (OctoMap headers stay in src/).
find_package(octomap REQUIRED)
canopy_add_component_family(submapper
  CORE src/submap_collection.cpp src/submap_mesh.cpp src/frame_carving.cpp src/batch_octree.cpp
  CORE_PRIVATE_INCLUDES ${OCTOMAP_INCLUDE_DIRS}
  CORE_PRIVATE_LINK ${OCTOMAP_LIBRARIES}
  PLUGIN plugin/submapper_component.cpp)
