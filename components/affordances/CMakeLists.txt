# Affordance extraction (Sec. 3.1-3.3): rules (Table 1), hypotheses, reachability (Eq. 5/6), poses, TSRs.
add_library(afford_affordances STATIC src/rules.cpp src/hypotheses.cpp src/projection.cpp)
target_include_directories(afford_affordances PUBLIC include)
target_link_libraries(afford_affordances PUBLIC afford_perception afford_reachability afford_robot PRIVATE fmt::fmt yaml-cpp)
afford_target_warnings(afford_affordances)

set(AFFORD_RULES_DIR ${CMAKE_CURRENT_SOURCE_DIR}/rules CACHE INTERNAL "shipped affordance rules")

add_library(afford_affordances_msg STATIC src/messages.cpp)
target_link_libraries(afford_affordances_msg PUBLIC afford_affordances afford_msgs afford_msgs_eigen)
afford_target_warnings(afford_affordances_msg)

add_executable(afford-affordances src/affordances_main.cpp)
target_link_libraries(afford-affordances PRIVATE afford_affordances_msg afford_perception_msg afford_core fmt::fmt)
afford_target_warnings(afford-affordances)
