# canopy-eval: evaluation of runs: trajectory error and mesh accuracy/completeness (PCL stays in src/mesh.cpp).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(PCL REQUIRED COMPONENTS common kdtree)
add_library(canopy_eval_core STATIC src/mesh.cpp src/trajectory.cpp)
target_include_directories(canopy_eval_core PUBLIC include)
target_include_directories(canopy_eval_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(canopy_eval_core PUBLIC Eigen3::Eigen PRIVATE ${PCL_COMMON_LIBRARIES} ${PCL_KDTREE_LIBRARIES})

add_executable(canopy-eval canopy_eval.cpp)
target_link_libraries(canopy-eval PRIVATE canopy_eval_core)
