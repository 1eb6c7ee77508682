# One folder per component family: src/ is the algorithm core (plain C++, no
# framework types), plugin/ the adapter registered with the host. A family includes only
# its own headers, the messages' and the shared rig's (tests/CMakeLists.txt checks it).
add_subdirectory(rig)
add_subdirectory(example)
add_subdirectory(sim)
add_subdirectory(dataset)
add_subdirectory(estimator)
add_subdirectory(depth)
add_subdirectory(mpc)
add_subdirectory(submapper)
add_subdirectory(planner)
add_subdirectory(mission)
add_subdirectory(anchor)
add_subdirectory(recorder)
