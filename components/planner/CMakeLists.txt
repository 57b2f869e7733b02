# The planner (Fig. 10): goals over hypotheses -> whole-body IK requests.
add_library(afford_planner STATIC src/goals.cpp)
target_include_directories(afford_planner PUBLIC include)
target_link_libraries(afford_planner PUBLIC afford_affordances PRIVATE fmt::fmt)
afford_target_warnings(afford_planner)

add_executable(afford-planner src/planner_main.cpp)
target_link_libraries(afford-planner PRIVATE afford_planner afford_ik_msg afford_affordances_msg afford_perception_msg afford_msgs_eigen afford_core fmt::fmt
                                             nlohmann_json::nlohmann_json)
afford_target_warnings(afford-planner)
