# afford-viewer (issue 19): the Foxglove WebSocket protocol over Boost.Beast (docs/dependencies.md).
find_package(Boost 1.74 REQUIRED)

# The protocol and the clients' subscriptions: no sockets, no DDS.
add_library(afford_viewer STATIC src/foxglove.cpp src/bridge.cpp)
target_include_directories(afford_viewer PUBLIC include)
target_link_libraries(afford_viewer PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
afford_target_warnings(afford_viewer)

# The project's messages in Foxglove's 3D schemas.
add_library(afford_viewer_scenes STATIC src/scenes.cpp)
target_link_libraries(afford_viewer_scenes PUBLIC afford_viewer afford_msgs
                                           PRIVATE nlohmann_json::nlohmann_json)
afford_target_warnings(afford_viewer_scenes)

add_library(afford_viewer_server STATIC src/ws_server.cpp)
target_link_libraries(afford_viewer_server PUBLIC afford_viewer PRIVATE Boost::boost afford_util
                                                                         fmt::fmt Threads::Threads)
afford_target_warnings(afford_viewer_server)

add_executable(afford-viewer src/viewer_main.cpp)
target_link_libraries(afford-viewer PRIVATE afford_viewer_server afford_viewer_scenes afford_core
                                            afford_msgs fmt::fmt)
afford_target_warnings(afford-viewer)
