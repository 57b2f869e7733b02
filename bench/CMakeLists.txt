# Benchmarks: figures and the commands that reproduce them are in docs/performance.md.
add_executable(dds_bench dds_bench.cpp)
target_link_libraries(dds_bench PRIVATE afford_core fastrtps fastcdr CLI11::CLI11 fmt::fmt)
afford_target_warnings(dds_bench)

find_package(benchmark REQUIRED)
find_library(OROCOS_KDL_LIB orocos-kdl)
find_library(KDL_PARSER_LIB kdl_parser)
if(OROCOS_KDL_LIB AND KDL_PARSER_LIB)
  add_executable(robot_bench robot_bench.cpp)
  target_link_libraries(robot_bench PRIVATE afford_robot benchmark::benchmark ${OROCOS_KDL_LIB} ${KDL_PARSER_LIB})
  target_compile_definitions(robot_bench PRIVATE AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}")
  afford_target_warnings(robot_bench)
endif()

add_executable(reachability_bench reachability_bench.cpp)
target_link_libraries(reachability_bench PRIVATE afford_reachability benchmark::benchmark)
target_compile_definitions(reachability_bench PRIVATE AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}")
afford_target_warnings(reachability_bench)

find_package(PCL 1.13 REQUIRED COMPONENTS common io filters features segmentation surface sample_consensus search kdtree)
add_executable(perception_bench perception_bench.cpp)
target_include_directories(perception_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_include_directories(perception_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/data)  # real_scans.hpp
target_link_libraries(perception_bench PRIVATE afford_perception_sim afford_scene_accuracy CLI11::CLI11 fmt::fmt pcl_common pcl_io
                      pcl_filters pcl_features pcl_segmentation pcl_surface pcl_sample_consensus pcl_search pcl_kdtree)
target_compile_definitions(perception_bench PRIVATE AFFORD_SCENES_DIR="${AFFORD_SCENES_DIR}")
afford_target_warnings(perception_bench)

add_executable(affordances_bench affordances_bench.cpp)
target_link_libraries(affordances_bench PRIVATE afford_affordances afford_perception_sim CLI11::CLI11 fmt::fmt)
target_compile_definitions(affordances_bench PRIVATE AFFORD_SCENES_DIR="${AFFORD_SCENES_DIR}"
                                                     AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}")
afford_target_warnings(affordances_bench)

add_executable(ik_bench ik_bench.cpp)
target_link_libraries(ik_bench PRIVATE afford_ik afford_reachability CLI11::CLI11 fmt::fmt)
target_compile_definitions(ik_bench PRIVATE AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}")
afford_target_warnings(ik_bench)

# Force-torque driver logic per sample (the bus itself: bench/ft_bench.sh in the vcan VM).
add_executable(ft_driver_bench ft_driver_bench.cpp)
target_link_libraries(ft_driver_bench PRIVATE afford_ft benchmark::benchmark)
afford_target_warnings(ft_driver_bench)

# Issue 20: afford record under load (a timed run; docs/performance.md).
add_executable(record_bench record_bench.cpp)
target_link_libraries(record_bench PRIVATE afford_core afford_mcap CLI11::CLI11 fmt::fmt)
afford_target_warnings(record_bench)
