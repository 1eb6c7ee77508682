# canopy-eval: evaluation of runs (trajectory error; mesh accuracy comes with the closed-loop mission).
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(canopy_eval_core STATIC src/trajectory.cpp)
target_include_directories(canopy_eval_core PUBLIC include)
target_link_libraries(canopy_eval_core PUBLIC Eigen3::Eigen)

add_executable(canopy-eval canopy_eval.cpp)
target_link_libraries(canopy-eval PRIVATE canopy_eval_core)
