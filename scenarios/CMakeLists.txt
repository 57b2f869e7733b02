# Scenarios: the scenario model and launcher logic (afford_scenario, no DDS); the `afford scenario`
# commands wire it to processes and heartbeats.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # yaml_checks.hpp reads vectors too
add_library(afford_scenario STATIC launcher/src/scenario.cpp launcher/src/supervisor.cpp launcher/src/systemd.cpp)
target_include_directories(afford_scenario PUBLIC launcher/include)
target_link_libraries(afford_scenario PUBLIC afford_util PRIVATE fmt::fmt yaml-cpp Eigen3::Eigen)
afford_target_warnings(afford_scenario)
set(AFFORD_SCENARIOS_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "shipped scenarios")
