# Benchmarks: figures and the commands that reproduce them are in docs/performance.md.
add_executable(dds_bench dds_bench.cpp)
target_link_libraries(dds_bench PRIVATE afford_core fastrtps fastcdr CLI11::CLI11 fmt::fmt)
afford_target_warnings(dds_bench)
