# Statecharts: the SCXML engine (afford_statechart) and, later, the statechart component and the
# verification statechart (issue 9).
find_library(TINYXML2_LIB tinyxml2 REQUIRED)
find_path(TINYXML2_INCLUDE tinyxml2.h REQUIRED)

add_library(afford_statechart STATIC engine/src/expression.cpp engine/src/statechart.cpp)
target_include_directories(afford_statechart PUBLIC engine/include PRIVATE ${TINYXML2_INCLUDE})
target_link_libraries(afford_statechart PRIVATE ${TINYXML2_LIB} fmt::fmt afford_util)
afford_target_warnings(afford_statechart)

add_executable(afford-statechart component/statechart_main.cpp)
target_link_libraries(afford-statechart PRIVATE afford_statechart afford_core afford_msgs_eigen fmt::fmt)
afford_target_warnings(afford-statechart)

# Verification (Sec. 5): the host of verification.scxml (library) and its component afford-verify.
add_library(afford_verification STATIC verification/src/verifier.cpp)
target_include_directories(afford_verification PUBLIC verification/include)
target_link_libraries(afford_verification PUBLIC afford_statechart afford_ik afford_affordances PRIVATE fmt::fmt)
afford_target_warnings(afford_verification)
set(AFFORD_STATECHARTS_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "shipped statecharts")

add_executable(afford-verify verification/src/verify_main.cpp)
target_link_libraries(afford-verify PRIVATE afford_verification afford_ik_msg afford_affordances_msg afford_core
                                            afford_msgs_eigen fmt::fmt)
afford_target_warnings(afford-verify)
