# Extended reachability maps (Sec. 2): grid, map storage, generation, fusion, queries.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

add_library(afford_reachability STATIC src/grid.cpp src/map.cpp src/generator.cpp src/query.cpp src/map_store.cpp src/slice.cpp)
target_include_directories(afford_reachability PUBLIC include)
target_link_libraries(afford_reachability PUBLIC afford_robot PRIVATE PkgConfig::ZSTD fmt::fmt Threads::Threads stb)
afford_target_warnings(afford_reachability)
target_compile_options(afford_reachability PRIVATE -O3)

add_executable(afford-reachability src/service_main.cpp)
target_link_libraries(afford-reachability PRIVATE afford_reachability afford_core afford_msgs_eigen)
afford_target_warnings(afford-reachability)
