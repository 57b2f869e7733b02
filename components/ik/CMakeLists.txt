# Whole-body IK with TSRs and static stability (Sec. 4), solved with Ipopt.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_library(afford_ik STATIC src/ik.cpp src/scene.cpp)
target_include_directories(afford_ik PUBLIC include)
target_link_libraries(afford_ik PUBLIC afford_affordances afford_robot PRIVATE PkgConfig::IPOPT fmt::fmt)
afford_target_warnings(afford_ik)
target_compile_options(afford_ik PRIVATE -Wno-unused-parameter)  # Ipopt's headers

add_library(afford_ik_msg STATIC src/messages.cpp src/scene_frames.cpp)
target_link_libraries(afford_ik_msg PUBLIC afford_ik afford_msgs PRIVATE afford_affordances_msg afford_perception_msg afford_msgs_eigen fmt::fmt)
afford_target_warnings(afford_ik_msg)

add_executable(afford-ik src/ik_main.cpp)
target_link_libraries(afford-ik PRIVATE afford_ik_msg afford_core afford_msgs_eigen fmt::fmt)
afford_target_warnings(afford-ik)
