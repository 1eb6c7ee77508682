# anchor.none | anchor.rigid | anchor.elastic: trajectory anchoring through re-estimation.
canopy_add_component_family(anchor
  CORE src/quaternion_average.cpp src/trajectory_anchor.cpp src/no_anchor.cpp src/rigid_anchor.cpp
       src/elastic_anchor.cpp
  PLUGIN plugin/anchor_component.cpp)
