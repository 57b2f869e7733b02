# Header-only part that generated message code needs (no Fast DDS headers in the public API).
add_library(afford_type_support INTERFACE)
target_include_directories(afford_type_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(afford_type_support INTERFACE nlohmann_json::nlohmann_json)

# DDS-free utilities every library may use (algorithms included): logging, parameters, safe files.
# shm_cleanup: file locks only, no Fast DDS headers (the tests' process helper uses it too).
add_library(afford_util STATIC src/log.cpp src/params.cpp src/rate_meter.cpp src/shm_cleanup.cpp src/data_dir.cpp
            src/files.cpp)
target_include_directories(afford_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(afford_util PUBLIC fmt::fmt yaml-cpp)
# data_dir(): the installed data folder relative to the prefix, else this source tree.
target_compile_definitions(afford_util PRIVATE AFFORD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               AFFORD_INSTALL_DATA_SUBDIR="${AFFORD_INSTALL_DATA_SUBDIR}")
afford_target_warnings(afford_util)

# The component runtime: everything that touches Fast DDS.
add_library(afford_core STATIC src/signals.cpp src/node.cpp src/cdr.cpp src/transport.cpp src/component.cpp
            src/heartbeat.cpp src/monitor.cpp)
target_link_libraries(afford_core PUBLIC afford_util afford_msgs Threads::Threads
                                  PRIVATE fastrtps fastcdr CLI11::CLI11)
target_compile_definitions(afford_core PRIVATE AFFORD_VERSION="${PROJECT_VERSION}")
afford_target_warnings(afford_core)
