# Simulators: scenes, ray casting and the RGB-D camera (afford-sim-camera).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(afford_sim STATIC src/scene.cpp src/raycast.cpp src/camera.cpp src/contact.cpp src/robot_sim.cpp)
target_include_directories(afford_sim PUBLIC include)
target_link_libraries(afford_sim PUBLIC Eigen3::Eigen afford_util afford_robot PRIVATE fmt::fmt yaml-cpp)
afford_target_warnings(afford_sim)
target_compile_options(afford_sim PRIVATE -O3)

set(AFFORD_SCENES_DIR ${CMAKE_CURRENT_SOURCE_DIR}/scenes CACHE INTERNAL "shipped scene files")

add_executable(afford-sim-camera src/camera_main.cpp)
target_link_libraries(afford-sim-camera PRIVATE afford_sim afford_core afford_robot_msg)
afford_target_warnings(afford-sim-camera)

add_executable(afford-sim-robot src/robot_main.cpp)
target_link_libraries(afford-sim-robot PRIVATE afford_sim afford_core afford_msgs_eigen)
afford_target_warnings(afford-sim-robot)

add_executable(afford-sim-contact src/contact_main.cpp)
target_link_libraries(afford-sim-contact PRIVATE afford_sim afford_core afford_msgs_eigen)
afford_target_warnings(afford-sim-contact)
