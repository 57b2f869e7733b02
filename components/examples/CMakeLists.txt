# The example components: a talker and a listener (with a service), the runtime's first demo.
add_library(afford_examples STATIC src/trajectory.cpp)
target_include_directories(afford_examples PUBLIC include)
target_link_libraries(afford_examples PUBLIC afford_util)
afford_target_warnings(afford_examples)

add_executable(afford-example-talker src/talker_main.cpp)
target_link_libraries(afford-example-talker PRIVATE afford_examples afford_core)
afford_target_warnings(afford-example-talker)

add_executable(afford-example-listener src/listener_main.cpp)
target_link_libraries(afford-example-listener PRIVATE afford_examples afford_core)
afford_target_warnings(afford-example-listener)
