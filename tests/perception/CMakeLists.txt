# The scenes' ground truth (which faces a view shows; matching them to what a segmenter found), for
# the perception tests and perception_bench; added by the top level when either is built.
add_library(afford_scene_accuracy STATIC scene_accuracy.cpp)
target_include_directories(afford_scene_accuracy PUBLIC .)
target_link_libraries(afford_scene_accuracy PUBLIC afford_perception_sim PRIVATE fmt::fmt)
afford_target_warnings(afford_scene_accuracy)
