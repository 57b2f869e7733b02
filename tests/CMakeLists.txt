include(GoogleTest)

add_library(afford_test_support STATIC support/test_support.cpp)
target_include_directories(afford_test_support PUBLIC support)
target_compile_definitions(afford_test_support PUBLIC AFFORD_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
target_link_libraries(afford_test_support PUBLIC afford_util)
afford_target_warnings(afford_test_support)

# afford_test(NAME LABEL SOURCES... [LIBS ...]): one gtest binary, registered with CTest under LABEL.
# DDS test binaries use support/test_main.cpp, which claims a DDS domain of their own.
function(afford_test name label)
  cmake_parse_arguments(ARG "DDS" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  if(ARG_DDS)
    target_sources(${name} PRIVATE support/test_main.cpp)
    target_link_libraries(${name} PRIVATE GTest::gtest)
  else()
    target_link_libraries(${name} PRIVATE GTest::gtest_main)
  endif()
  target_link_libraries(${name} PRIVATE afford_test_support ${ARG_LIBS})
  afford_target_warnings(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_test(NAME ${name} COMMAND ${name} --gtest_brief=1)
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT ${ARG_TIMEOUT})
endfunction()

# Under sanitizers the code runs several times slower (ASan+UBSan: 2-5x in the IK and perception
# tests, docs/testing.md "Sanitizers"). afford_scale_tests(), called at the end of each tests folder,
# multiplies every test's TIMEOUT by AFFORD_TEST_TIME_SCALE and hands it to the test, so the tests'
# own bounded waits stretch alike (test_support's time_scale(), $AFFORD_TEST_TIME_SCALE in the
# scripts); the IK stretches its own budgets (AFFORD_BUILD_SLOWDOWN, cmake/AffordCompileOptions).
set(AFFORD_TEST_TIME_SCALE ${AFFORD_BUILD_SLOWDOWN} CACHE STRING
    "Factor (a whole number >= 1) on every test's timeouts and time budgets")
if(NOT AFFORD_TEST_TIME_SCALE MATCHES "^[1-9][0-9]*$")
  message(FATAL_ERROR "AFFORD_TEST_TIME_SCALE must be a whole number >= 1, not '${AFFORD_TEST_TIME_SCALE}'")
endif()
function(afford_scale_tests)
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS tests)
    get_test_property(${t} TIMEOUT timeout)
    if(timeout)
      math(EXPR timeout "${timeout} * ${AFFORD_TEST_TIME_SCALE}")
      set_tests_properties(${t} PROPERTIES TIMEOUT ${timeout})
    endif()
    set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT AFFORD_TEST_TIME_SCALE=${AFFORD_TEST_TIME_SCALE})
  endforeach()
endfunction()

# The C++ sources as .clang-format says (skips without Debian 12's clang-format or outside git).
add_test(NAME format_check COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(format_check PROPERTIES LABELS unit TIMEOUT 120 SKIP_RETURN_CODE 77)

# Hostile inputs (issue 25): malformed clouds, URDFs, maps, charts, scenarios, special files as
# inputs and outputs, absurd numbers; each must end in a clear error, in bounded time and memory.
add_test(NAME hostile_inputs_test
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/hostile_inputs.py ${CMAKE_BINARY_DIR}/bin
                 --sanitized=${AFFORD_SANITIZE})
set_tests_properties(hostile_inputs_test PROPERTIES LABELS fuzz TIMEOUT 180)
add_subdirectory(fuzz)

# The real test data's manifest and scripts/fetch-test-data.sh (no network: --verify and --from).
add_test(NAME test_data_manifest_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_data_manifest_test.sh
                                              ${PROJECT_SOURCE_DIR})
set_tests_properties(test_data_manifest_test PROPERTIES LABELS unit TIMEOUT 60)

afford_test(params_test unit SOURCES unit/params_test.cpp LIBS afford_util)
afford_test(data_dir_test unit SOURCES unit/data_dir_test.cpp LIBS afford_util)
afford_test(goals_test unit SOURCES unit/goals_test.cpp LIBS afford_planner)
afford_test(cli_suggest_test unit SOURCES unit/cli_suggest_test.cpp LIBS afford_cli_support)
afford_test(introspection_test unit SOURCES unit/introspection_test.cpp LIBS afford_core afford_cli_support)
afford_test(transport_test unit SOURCES unit/transport_test.cpp LIBS afford_core)
afford_test(shm_clean_stale_test unit SOURCES unit/shm_clean_stale_test.cpp LIBS afford_util)
add_test(NAME idl_introspect_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/unit/idl_introspect_test.py
                 ${PROJECT_SOURCE_DIR}/scripts/idl_introspect.py)
set_tests_properties(idl_introspect_test PROPERTIES LABELS unit TIMEOUT 60)

afford_test(node_test integration DDS SOURCES integration/node_test.cpp LIBS afford_core)
afford_test(process_test integration DDS SOURCES integration/process_test.cpp LIBS afford_core
            TIMEOUT 240)
# Issue 24: component list complete against 8 live components; a scenario refused beside a stray.
afford_test(cli_discovery_test integration DDS SOURCES integration/cli_discovery_test.cpp
            LIBS afford_core TIMEOUT 240)
# Issue 24: afford param get|set on a live camera.
afford_test(param_test integration DDS SOURCES integration/param_test.cpp LIBS afford_core
            TIMEOUT 180)
target_compile_definitions(param_test PRIVATE AFFORD_SCENES_DIR="${AFFORD_SCENES_DIR}")
afford_test(viewer_bridge_test unit SOURCES viewer/bridge_test.cpp viewer/scenes_test.cpp
                                         viewer/robot_page_test.cpp viewer/send_queue_test.cpp
                                         viewer/robot_frames_test.cpp viewer/reachability_page_test.cpp
            LIBS afford_viewer afford_viewer_scenes afford_viewer_server nlohmann_json::nlohmann_json)
# Issue 19: afford-viewer's Foxglove channels, read by Foxglove's own client in Node.js.
add_test(NAME viewer_foxglove_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/foxglove_client_test.sh
                                           ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(viewer_foxglove_test PROPERTIES LABELS integration TIMEOUT 240
                                                     SKIP_RETURN_CODE 77)
# Issue 19: every IDL file's advertised schema parses with Foxglove's own OMG IDL parser.
add_test(NAME viewer_idl_schemas_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/idl_schemas_test.sh
                                              ${PROJECT_SOURCE_DIR})
set_tests_properties(viewer_idl_schemas_test PROPERTIES LABELS unit TIMEOUT 120 SKIP_RETURN_CODE 77)
# Issue 19: the viewer's page in headless Chromium beside the staircase scene's perception.
add_test(NAME viewer_browser_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/browser_test.sh
                                          ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(viewer_browser_test PROPERTIES LABELS e2e TIMEOUT 420 SKIP_RETURN_CODE 77)
# Issue 24: topic pub into topic echo.
afford_test(topic_pub_test integration DDS SOURCES integration/topic_pub_test.cpp LIBS afford_core
            TIMEOUT 180)

add_test(NAME shm_cleanup_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/shm_cleanup_test.sh
                                       ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(shm_cleanup_test PROPERTIES LABELS e2e TIMEOUT 120)
add_test(NAME shm_room_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/shm_room_test.sh
                                    ${CMAKE_BINARY_DIR}/bin ${AFFORD_SCENES_DIR})
set_tests_properties(shm_room_test PROPERTIES LABELS e2e TIMEOUT 180)
add_test(NAME localhost_only_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/localhost_only_test.sh
                                          ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(localhost_only_test PROPERTIES LABELS e2e TIMEOUT 120)

if(AFFORD_BUILD_INTEROP)
  add_subdirectory(interop)
endif()

# Robot library: against Orocos KDL (test-only oracle), finite differences and closed forms.
find_library(OROCOS_KDL_LIB orocos-kdl)
find_library(KDL_PARSER_LIB kdl_parser)
if(OROCOS_KDL_LIB AND KDL_PARSER_LIB)
  afford_test(robot_kinematics_test unit SOURCES robot/kinematics_test.cpp
              LIBS afford_robot ${OROCOS_KDL_LIB} ${KDL_PARSER_LIB})
  target_compile_definitions(robot_kinematics_test PRIVATE
    AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}"
    AFFORD_TEST_DESCRIPTIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/robot/descriptions")
else()
  message(WARNING "Orocos KDL / kdl_parser not found: robot_kinematics_test is not built")
endif()
add_test(NAME robot_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robot/robot_cli_test.sh ${CMAKE_BINARY_DIR}/bin
                                     ${AFFORD_ROBOT_MODELS_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/robot/descriptions)
set_tests_properties(robot_cli_test PROPERTIES LABELS integration TIMEOUT 60)

afford_test(reachability_test unit SOURCES reachability/reachability_test.cpp LIBS afford_reachability TIMEOUT 300)
target_compile_definitions(reachability_test PRIVATE AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}")
add_test(NAME reachability_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reachability/reachability_cli_test.sh
                                            ${CMAKE_BINARY_DIR}/bin ${AFFORD_ROBOT_MODELS_DIR})
set_tests_properties(reachability_cli_test PROPERTIES LABELS integration TIMEOUT 120)
afford_test(reachability_service_test integration DDS SOURCES reachability/service_test.cpp
            LIBS afford_reachability afford_core TIMEOUT 120)
target_compile_definitions(reachability_service_test PRIVATE AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}")

# Perception: accuracy on the shipped scenes, real scans, bad input.
# afford_scene_accuracy (the scenes' ground truth) comes from tests/perception/CMakeLists.txt.
afford_test(perception_accuracy_test unit SOURCES perception/perception_accuracy_test.cpp
            LIBS afford_scene_accuracy fmt::fmt TIMEOUT 300)
target_compile_definitions(perception_accuracy_test PRIVATE AFFORD_SCENES_DIR="${AFFORD_SCENES_DIR}")
# Issue 18, point 1: the head camera's pose from the robot's states at each cloud's stamp.
afford_test(head_scan_test integration SOURCES perception/head_scan_test.cpp
            LIBS afford_perception_sim afford_sim afford_robot afford_memory TIMEOUT 300)
target_compile_definitions(head_scan_test PRIVATE AFFORD_SCENES_DIR="${AFFORD_SCENES_DIR}")
afford_test(perception_realdata_test unit SOURCES perception/perception_realdata_test.cpp LIBS afford_perception
            TIMEOUT 300)
# The labelled scans' per-point labels are read with PCL (afford's loader keeps x, y, z only).
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
afford_test(cylinder_precision_test unit SOURCES perception/cylinder_precision_test.cpp
            LIBS afford_perception fmt::fmt pcl_common pcl_io TIMEOUT 300)
target_include_directories(cylinder_precision_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_include_directories(cylinder_precision_test PRIVATE data)
afford_test(gravity_estimate_test unit SOURCES perception/gravity_estimate_test.cpp
            LIBS afford_scene_accuracy afford_perception fmt::fmt TIMEOUT 300)
target_compile_definitions(gravity_estimate_test PRIVATE AFFORD_SCENES_DIR="${AFFORD_SCENES_DIR}")
target_include_directories(gravity_estimate_test PRIVATE data)
afford_test(perception_input_test unit SOURCES perception/perception_input_test.cpp
            LIBS afford_scene_accuracy afford_perception afford_sim afford_util)
target_compile_definitions(perception_input_test PRIVATE AFFORD_SCENES_DIR="${AFFORD_SCENES_DIR}")
afford_test(perception_process_test integration DDS SOURCES perception/perception_process_test.cpp
            LIBS afford_scene_accuracy afford_perception_msg afford_robot afford_core TIMEOUT 180)
target_compile_definitions(perception_process_test PRIVATE AFFORD_SCENES_DIR="${AFFORD_SCENES_DIR}")
add_test(NAME perceive_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/perception/perceive_cli_test.sh ${CMAKE_BINARY_DIR}/bin
                                        ${AFFORD_SCENES_DIR})
set_tests_properties(perceive_cli_test PROPERTIES LABELS integration TIMEOUT 120)

# Affordances: rules, hypotheses, Eq. 5/6, TSRs.
afford_test(affordances_test unit SOURCES affordances/affordances_test.cpp LIBS afford_affordances)
target_compile_definitions(affordances_test PRIVATE AFFORD_RULES_DIR="${AFFORD_RULES_DIR}"
                                                     AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}")
afford_test(scene_affordances_test integration SOURCES affordances/scene_affordances_test.cpp
            LIBS afford_affordances afford_scene_accuracy TIMEOUT 300)
target_compile_definitions(scene_affordances_test PRIVATE AFFORD_RULES_DIR="${AFFORD_RULES_DIR}"
  AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}" AFFORD_SCENES_DIR="${AFFORD_SCENES_DIR}")
afford_test(affordances_process_test integration DDS SOURCES affordances/affordances_process_test.cpp
            LIBS afford_reachability afford_core TIMEOUT 180)
target_compile_definitions(affordances_process_test PRIVATE AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}"
                                                            AFFORD_SCENES_DIR="${AFFORD_SCENES_DIR}")

# Whole-body IK (Ipopt).
afford_test(ik_test unit SOURCES ik/ik_test.cpp LIBS afford_ik afford_reachability TIMEOUT 300)
target_compile_definitions(ik_test PRIVATE AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}")
afford_test(staircase_ik_test integration DDS SOURCES ik/staircase_ik_test.cpp
            LIBS afford_ik afford_ik_msg afford_scene_accuracy TIMEOUT 300)
target_compile_definitions(staircase_ik_test PRIVATE AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}"
                                                     AFFORD_SCENES_DIR="${AFFORD_SCENES_DIR}")
afford_test(ik_service_test integration DDS SOURCES ik/ik_service_test.cpp LIBS afford_ik afford_ik_msg afford_reachability afford_core afford_msgs_eigen
            TIMEOUT 120)
target_compile_definitions(ik_service_test PRIVATE AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}")

# HAL: the CAN force-torque sensor. The protocol and driver logic without a socket; the processes
# on real SocketCAN inside the vcan VM (this kernel has no AF_CAN; the test skips only where the
# VM cannot start).
afford_test(ft_protocol_test unit SOURCES hal/ft_protocol_test.cpp LIBS afford_ft)
afford_test(ft_vcan_test e2e DDS SOURCES hal/ft_vcan_test.cpp LIBS afford_ft afford_core afford_msgs_eigen)
set_tests_properties(ft_vcan_test PROPERTIES LABELS "e2e;socketcan")
add_test(NAME ft_vcan_vm_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hal/run_in_vcan_vm.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/bin/ft_vcan_test --gtest_brief=1)
# Serial: the VM's emulated CPUs are the host's cores; other tests beside it make it stall.
set_tests_properties(ft_vcan_vm_test PROPERTIES LABELS "e2e;socketcan" TIMEOUT 600 SKIP_RETURN_CODE 77
                                                RUN_SERIAL TRUE)

# The vcan VM itself: a guest that never starts its command, hangs or crashes fails (injected faults).
add_test(NAME vcan_vm_watchdog_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hal/vcan_vm_watchdog_test.sh
                                            ${PROJECT_SOURCE_DIR})
set_tests_properties(vcan_vm_watchdog_test PROPERTIES LABELS "e2e;socketcan" TIMEOUT 300 SKIP_RETURN_CODE 77
                                                      RUN_SERIAL TRUE)

# Statecharts: the SCXML engine.
afford_test(statechart_test unit SOURCES statecharts/statechart_test.cpp LIBS afford_statechart)
afford_test(statechart_process_test integration DDS SOURCES statecharts/statechart_process_test.cpp LIBS afford_core)

# Simulation: the contact model of verification.
afford_test(contact_test unit SOURCES sim/contact_test.cpp LIBS afford_sim)
target_compile_definitions(contact_test PRIVATE AFFORD_SCENES_DIR="${AFFORD_SCENES_DIR}")
afford_test(verification_test integration SOURCES statecharts/verification_test.cpp
            LIBS afford_verification afford_sim afford_scene_accuracy afford_perception TIMEOUT 300)
target_compile_definitions(verification_test PRIVATE AFFORD_SCENES_DIR="${AFFORD_SCENES_DIR}"
  AFFORD_STATECHARTS_DIR="${AFFORD_STATECHARTS_DIR}" AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}"
  AFFORD_RULES_DIR="${AFFORD_RULES_DIR}")
afford_test(state_buffer_test unit SOURCES robot/state_buffer_test.cpp LIBS afford_robot)
afford_test(robot_sim_test unit SOURCES sim/robot_sim_test.cpp LIBS afford_sim)
target_compile_definitions(robot_sim_test PRIVATE AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}")
afford_test(robot_process_test integration DDS SOURCES sim/robot_process_test.cpp LIBS afford_core afford_msgs_eigen)
afford_test(contact_process_test integration DDS SOURCES sim/contact_process_test.cpp LIBS afford_core afford_msgs_eigen fmt::fmt)

# The loop of Fig. 11 end to end, forces over SocketCAN: the swing-door experiment (Fig. 12) and the
# staircase's handrail; natively where the kernel has vcan, else on two PCs, the CAN PC being the
# vcan VM (swing_door_vm_test).
afford_test(swing_door_test e2e DDS SOURCES statecharts/swing_door_test.cpp
            LIBS afford_can afford_core fmt::fmt yaml-cpp nlohmann_json::nlohmann_json TIMEOUT 2400)
set_tests_properties(swing_door_test PROPERTIES LABELS "e2e;socketcan")
target_compile_definitions(swing_door_test PRIVATE AFFORD_SCENARIOS_DIR="${AFFORD_SCENARIOS_DIR}"
                                                   AFFORD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME swing_door_vm_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/statecharts/swing_door_vm_test.sh
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}
                 ${AFFORD_ROBOT_MODELS_DIR}/armar4_like/armar4_like.yaml)
# (TIMEOUT: each of its two scenarios waits by progress, at most 900 s, its VM ends by 1100 s:
# swing_door_test.cpp.)
set_tests_properties(swing_door_vm_test PROPERTIES LABELS "e2e;socketcan" TIMEOUT 2400 SKIP_RETURN_CODE 77
                                                   RUN_SERIAL TRUE RESOURCE_LOCK afford_map_cache)
afford_test(verification_params_test unit SOURCES statecharts/verification_params_test.cpp
            LIBS afford_verification afford_statechart yaml-cpp)
target_compile_definitions(verification_params_test PRIVATE AFFORD_STATECHARTS_DIR="${AFFORD_STATECHARTS_DIR}")
afford_test(verifier_geometry_test unit SOURCES statecharts/verifier_geometry_test.cpp LIBS afford_verification afford_statechart)
target_compile_definitions(verifier_geometry_test PRIVATE AFFORD_STATECHARTS_DIR="${AFFORD_STATECHARTS_DIR}")
afford_test(verify_process_test integration DDS SOURCES statecharts/verify_process_test.cpp
            LIBS afford_reachability afford_core afford_msgs_eigen TIMEOUT 600)
target_compile_definitions(verify_process_test PRIVATE AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}"
                                                       AFFORD_SCENES_DIR="${AFFORD_SCENES_DIR}")

# Scenarios: files and the launcher.
afford_test(scenario_test unit SOURCES scenarios/scenario_test.cpp LIBS afford_scenario)
target_compile_definitions(scenario_test PRIVATE AFFORD_SCENARIOS_DIR="${AFFORD_SCENARIOS_DIR}")
add_test(NAME scenario_install_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/scenario_install_test.sh
                                           ${CMAKE_BINARY_DIR}/bin ${AFFORD_SCENARIOS_DIR})
set_tests_properties(scenario_install_test PROPERTIES LABELS integration TIMEOUT 60 SKIP_RETURN_CODE 77)
add_test(NAME scenario_launch_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/scenario_launch_test.sh
                                          ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(scenario_launch_test PROPERTIES LABELS e2e TIMEOUT 180)
add_test(NAME staircase_scenario_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/staircase_scenario_test.sh
                                             ${CMAKE_BINARY_DIR}/bin ${AFFORD_SCENARIOS_DIR} ${CMAKE_BINARY_DIR}/test-data/cache)
# Both make the coarse maps once in the same cache folder: never at the same time.
set_tests_properties(staircase_scenario_test PROPERTIES LABELS e2e TIMEOUT 420 RESOURCE_LOCK afford_map_cache)
add_test(NAME two_host_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/two_host_test.sh
                                    ${CMAKE_BINARY_DIR}/bin ${AFFORD_SCENARIOS_DIR} ${CMAKE_BINARY_DIR}/test-data/cache)
set_tests_properties(two_host_test PROPERTIES LABELS e2e TIMEOUT 420 RESOURCE_LOCK afford_map_cache)
add_test(NAME table_scenario_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/table_scenario_test.sh
                                          ${CMAKE_BINARY_DIR}/bin ${AFFORD_SCENARIOS_DIR} ${CMAKE_BINARY_DIR}/test-data/cache)
set_tests_properties(table_scenario_test PROPERTIES LABELS e2e TIMEOUT 240 RESOURCE_LOCK afford_map_cache)
# The README's "Using it" lines, one by one, each against what the README says it does.
add_test(NAME readme_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/readme_test.sh
                                  ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(readme_test PROPERTIES LABELS e2e TIMEOUT 900 RESOURCE_LOCK afford_map_cache)

# Installed as a robot PC gets it: cmake --install + find_package(afford) from a user's project, the
# Debian packages (CPack) running a scenario, with the source tree and the build folder hidden.
add_test(NAME install_package_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_package_test.sh
                                           ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(install_package_test PROPERTIES LABELS e2e TIMEOUT 400)

# Issue 18, points 2 and 3: the affordance memory.
afford_test(memory_test unit SOURCES memory/memory_test.cpp LIBS afford_memory)
afford_test(memory_process_test integration DDS SOURCES memory/memory_process_test.cpp
            LIBS afford_reachability afford_core TIMEOUT 180)
target_compile_definitions(memory_process_test PRIVATE AFFORD_ROBOT_MODELS_DIR="${AFFORD_ROBOT_MODELS_DIR}"
                                                       AFFORD_SCENES_DIR="${AFFORD_SCENES_DIR}")

# Issue 20: the MCAP container (round trip, files cut short, corrupt files, a full disk).
afford_test(mcap_test unit SOURCES recorder/mcap_test.cpp LIBS afford_mcap afford_util)
afford_test(recorder_test unit SOURCES recorder/recorder_test.cpp LIBS afford_recorder)
afford_test(record_test integration DDS SOURCES recorder/record_test.cpp
            LIBS afford_mcap nlohmann_json::nlohmann_json TIMEOUT 300)
target_compile_definitions(record_test PRIVATE
                           AFFORD_VIEWER_WEB="${PROJECT_SOURCE_DIR}/components/viewer/web"
                           AFFORD_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# ... and the round trip: a recording's clouds replayed into perception and affordances give the
# live run's primitives and hypotheses.
add_test(NAME replay_perception_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/recorder/replay_perception_test.sh
                                             ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(replay_perception_test PROPERTIES LABELS e2e TIMEOUT 300 SKIP_RETURN_CODE 77)
afford_test(bag_cli_test integration SOURCES recorder/bag_cli_test.cpp
            LIBS afford_mcap nlohmann_json::nlohmann_json)
# ... and the file read by the ecosystem's MCAP library (npm @mcap/core) in Node.js.
afford_test(mcap_node_test integration SOURCES recorder/mcap_node_test.cpp
            LIBS afford_mcap afford_util nlohmann_json::nlohmann_json)
target_compile_definitions(mcap_node_test PRIVATE
                           AFFORD_VIEWER_WEB="${PROJECT_SOURCE_DIR}/components/viewer/web"
                           AFFORD_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

afford_scale_tests()
