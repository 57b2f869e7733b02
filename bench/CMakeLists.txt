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
