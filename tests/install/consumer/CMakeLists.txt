# A user's project against an installed afford (tests/install/install_test.sh builds it): typed
# DDS samples through afford::core and the bundled robot's kinematics through afford::robot.
cmake_minimum_required(VERSION 3.22)
project(afford_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(afford 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE afford::core afford::robot afford::msgs_eigen)
target_compile_definitions(consumer PRIVATE AFFORD_DATA="${afford_DATA_DIR}")
