# mission.*: goal sequences and mission bookkeeping.
canopy_add_component_family(mission CORE src/mission.cpp PLUGIN plugin/mission_component.cpp)
