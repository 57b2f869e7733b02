# The robot library: URDF model, whole-body kinematics, stability, manipulability (no DDS).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_library(URDFDOM_MODEL_LIB urdfdom_model REQUIRED)
find_library(CONSOLE_BRIDGE_LIB console_bridge REQUIRED)

add_library(afford_robot STATIC src/model.cpp src/kinematics.cpp src/stance.cpp src/stability.cpp src/manipulability.cpp
                                src/description.cpp src/collision.cpp src/leg_ik.cpp src/state_buffer.cpp
                                src/robot_tracker.cpp)
target_include_directories(afford_robot PUBLIC include)
target_link_libraries(afford_robot PUBLIC Eigen3::Eigen afford_util PRIVATE ${URDFDOM_MODEL_LIB}
                                          ${CONSOLE_BRIDGE_LIB} yaml-cpp fmt::fmt)
afford_target_warnings(afford_robot)
# Map generation calls the kinematics hundreds of millions of times: optimise it fully in every
# build type (RelWithDebInfo is -O2).
target_compile_options(afford_robot PRIVATE -O3)
set(AFFORD_ROBOT_MODELS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/models CACHE INTERNAL "")

# RobotState messages as robot types (for the components that track the robot's frames).
add_library(afford_robot_msg STATIC src/messages.cpp)
target_link_libraries(afford_robot_msg PUBLIC afford_robot afford_msgs afford_msgs_eigen PRIVATE fmt::fmt)
afford_target_warnings(afford_robot_msg)
