# Perception (Sec. 3): point clouds -> environmental primitives. PCL is used for file I/O and for
# unorganized clouds (voxel grid, outlier removal, range image); it stays out of the public headers.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters)
find_package(Boost REQUIRED)

add_library(afford_perception STATIC src/segmentation.cpp src/cylinders.cpp src/gravity.cpp src/outline.cpp src/io.cpp
                                     src/cloud_headers.cpp
                                     src/organize.cpp src/params.cpp)
target_include_directories(afford_perception PUBLIC include)
target_include_directories(afford_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(afford_perception PUBLIC Eigen3::Eigen afford_util
                                        PRIVATE fmt::fmt Boost::boost pcl_common pcl_io pcl_filters)
afford_target_warnings(afford_perception)
target_compile_options(afford_perception PRIVATE -O3)

# Message conversions (generated IDL types) for the process and the CLI.
add_library(afford_perception_msg STATIC src/messages.cpp)
target_link_libraries(afford_perception_msg PUBLIC afford_perception afford_msgs afford_msgs_eigen PRIVATE fmt::fmt)
afford_target_warnings(afford_perception_msg)

add_executable(afford-perception src/perception_main.cpp)
target_link_libraries(afford-perception PRIVATE afford_perception_msg afford_robot_msg afford_core fmt::fmt)
afford_target_warnings(afford-perception)

# Rendered scene views as perception input (header only; for the CLI, benchmarks and tests).
add_library(afford_perception_sim INTERFACE)
target_link_libraries(afford_perception_sim INTERFACE afford_perception afford_sim)
