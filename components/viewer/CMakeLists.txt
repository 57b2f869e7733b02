# afford-viewer (issue 19): the Foxglove WebSocket protocol over Boost.Beast (docs/dependencies.md).
find_package(Boost 1.74 REQUIRED)

# The protocol and the clients' subscriptions: no sockets, no DDS.
add_library(afford_viewer STATIC src/foxglove.cpp src/bridge.cpp)
target_include_directories(afford_viewer PUBLIC include)
target_link_libraries(afford_viewer PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
afford_target_warnings(afford_viewer)

# The project's messages in Foxglove's 3D schemas.
add_library(afford_viewer_scenes STATIC src/scenes.cpp src/robot_page.cpp src/foxglove_cdr.cpp
                                src/robot_frames.cpp src/reachability_page.cpp)
target_link_libraries(afford_viewer_scenes PUBLIC afford_viewer afford_msgs afford_robot
                                                  afford_reachability
                                           PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
afford_target_warnings(afford_viewer_scenes)

add_library(afford_viewer_server STATIC src/ws_server.cpp)
target_link_libraries(afford_viewer_server PUBLIC afford_viewer PRIVATE Boost::boost afford_util
                                                                         fmt::fmt Threads::Threads)
afford_target_warnings(afford_viewer_server)

add_executable(afford-viewer src/viewer_main.cpp)
target_link_libraries(afford-viewer PRIVATE afford_viewer_server afford_viewer_scenes afford_core
                                            afford_msgs fmt::fmt)
afford_target_warnings(afford-viewer)

# The page (web/src: three.js, urdf-loader and Foxglove's client and CDR decoder from the npm
# packages scripts/install-deps.sh installs), bundled by esbuild into web/dist, which the viewer
# serves from the data folder (web_root). Without the packages there is no page; Foxglove still
# connects.
set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
if(EXISTS ${web}/node_modules/.bin/esbuild)
  find_program(AFFORD_NPM npm REQUIRED)
  file(GLOB page_sources CONFIGURE_DEPENDS ${web}/src/*.js)
  add_custom_command(OUTPUT ${web}/dist/main.js ${web}/dist/segments_worker.js ${web}/dist/index.html
                     COMMAND ${AFFORD_NPM} run --silent build
                     WORKING_DIRECTORY ${web}
                     DEPENDS ${page_sources} ${web}/index.html ${web}/package.json ${web}/package-lock.json
                     COMMENT "Bundling afford-viewer's page (esbuild)")
  add_custom_target(afford_viewer_page ALL DEPENDS ${web}/dist/main.js)
  install(DIRECTORY ${web}/dist/ DESTINATION ${CMAKE_INSTALL_DATADIR}/afford/components/viewer/web/dist
          COMPONENT runtime)
else()
  message(STATUS "afford-viewer: no page (components/viewer/web/node_modules missing: scripts/install-deps.sh)")
endif()
