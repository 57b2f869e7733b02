# The affordance memory (Fig. 11's belief): primitives and hypotheses in the world across views,
# associated, fused, forgotten in view, with the verification results attached.
find_package(Boost REQUIRED)
add_library(afford_memory STATIC src/memory.cpp)
target_include_directories(afford_memory PUBLIC include)
target_link_libraries(afford_memory PUBLIC afford_affordances afford_perception PRIVATE fmt::fmt Boost::boost)
afford_target_warnings(afford_memory)

add_library(afford_memory_msg STATIC src/messages.cpp)
target_link_libraries(afford_memory_msg PUBLIC afford_memory afford_affordances_msg afford_perception_msg afford_msgs afford_msgs_eigen)
afford_target_warnings(afford_memory_msg)

add_executable(afford-memory src/memory_main.cpp)
target_link_libraries(afford-memory PRIVATE afford_memory_msg afford_core fmt::fmt nlohmann_json::nlohmann_json)
afford_target_warnings(afford-memory)
