# The affordance memory (Fig. 11's belief): primitives and hypotheses in the world across views,
# associated, fused, forgotten in view, with the verification results attached.
find_package(Boost REQUIRED)
add_library(afford_memory STATIC src/memory.cpp)
target_include_directories(afford_memory PUBLIC include)
target_link_libraries(afford_memory PUBLIC afford_affordances afford_perception PRIVATE fmt::fmt Boost::boost)
afford_target_warnings(afford_memory)
