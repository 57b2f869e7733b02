# The `afford` command-line tool.
add_library(afford_cli_support STATIC yaml_print.cpp suggest.cpp)
target_link_libraries(afford_cli_support PUBLIC nlohmann_json::nlohmann_json PRIVATE yaml-cpp fmt::fmt)
target_include_directories(afford_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
afford_target_warnings(afford_cli_support)

add_executable(afford main.cpp describe_cmd.cpp param_cmd.cpp robot_cmd.cpp reachability_cmd.cpp perception_cmd.cpp ik_cmd.cpp verify_cmd.cpp memory_cmd.cpp doctor_cmd.cpp look_cmd.cpp scenario_cmd.cpp
               scenario_install.cpp snapshot_cmd.cpp bag_cmd.cpp record_cmd.cpp play_cmd.cpp child.cpp)
target_link_libraries(afford PRIVATE afford_cli_support afford_core afford_statechart afford_robot afford_reachability afford_perception_msg afford_affordances_msg afford_ik afford_perception_sim afford_scenario afford_recorder CLI11::CLI11 nlohmann_json::nlohmann_json)
afford_target_warnings(afford)
target_compile_definitions(afford PRIVATE AFFORD_VERSION="${PROJECT_VERSION}"
                                          AFFORD_DOC_DIR="${CMAKE_INSTALL_FULL_DOCDIR}")
