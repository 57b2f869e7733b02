# Recording and replay (issue 20). afford_mcap: the MCAP container format (https://mcap.dev/spec),
# written here since Debian 12 packages no MCAP library; zstd compresses the chunks, zlib's crc32
# is MCAP's CRC. No DDS in it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)

add_library(afford_mcap STATIC src/writer.cpp src/reader.cpp)
target_include_directories(afford_mcap PUBLIC include)
target_link_libraries(afford_mcap PRIVATE fmt::fmt PkgConfig::ZSTD ZLIB::ZLIB)
afford_target_warnings(afford_mcap)

# The recorder's logic: a bounded queue from any thread to one writing thread (no DDS; `afford
# record` wires it to the topics).
add_library(afford_recorder STATIC src/recorder.cpp)
target_include_directories(afford_recorder PUBLIC include)
target_link_libraries(afford_recorder PUBLIC afford_mcap Threads::Threads PRIVATE fmt::fmt)
afford_target_warnings(afford_recorder)
