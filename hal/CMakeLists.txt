# Hardware abstraction: SocketCAN (hal/can) and the ATI Net CAN OEM force-torque sensor (hal/ft):
# protocol, driver logic, board simulator, and the processes afford-ft-driver and afford-ft-sim.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(afford_can STATIC can/src/frame.cpp can/src/socket.cpp)
target_include_directories(afford_can PUBLIC can/include)
target_link_libraries(afford_can PRIVATE fmt::fmt)
afford_target_warnings(afford_can)

add_library(afford_ft STATIC ft/src/protocol.cpp ft/src/driver.cpp ft/src/board_sim.cpp)
target_include_directories(afford_ft PUBLIC ft/include)
target_link_libraries(afford_ft PUBLIC afford_can afford_util Eigen3::Eigen PRIVATE fmt::fmt yaml-cpp)
afford_target_warnings(afford_ft)

add_executable(afford-ft-driver ft/src/driver_main.cpp)
target_link_libraries(afford-ft-driver PRIVATE afford_ft afford_core afford_msgs_eigen)
afford_target_warnings(afford-ft-driver)

add_executable(afford-ft-sim ft/src/sim_main.cpp)
target_link_libraries(afford-ft-sim PRIVATE afford_ft afford_core afford_msgs_eigen)
afford_target_warnings(afford-ft-sim)

set(AFFORD_FT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/ft CACHE INTERNAL "hal/ft sources (board files)")
