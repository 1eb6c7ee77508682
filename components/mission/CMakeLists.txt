# mission.*: goal sequences and mission bookkeeping.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(canopy_mission_core STATIC src/mission.cpp)
target_include_directories(canopy_mission_core PUBLIC include)
target_link_libraries(canopy_mission_core PUBLIC Eigen3::Eigen)

canopy_add_plugin(canopy_mission
  SOURCES plugin/mission_component.cpp
  LINK canopy_mission_core canopy::msgs)
