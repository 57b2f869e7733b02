add_subdirectory(examples)
add_subdirectory(robot)
add_subdirectory(reachability)
