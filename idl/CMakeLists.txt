# The project's IDL types: one library of generated code for every component and tool.
afford_add_idl(afford_msgs FILES
  afford/msg/common.idl
  afford/msg/sensors.idl
  afford/msg/system.idl
  afford/msg/rpc.idl
  afford/msg/examples.idl
  afford/msg/bench.idl
  afford/msg/reachability.idl
  afford/msg/perception.idl
  afford/msg/affordances.idl
  afford/msg/ik.idl
  afford/msg/ft.idl
  afford/msg/statechart.idl
  afford/msg/robot.idl
  afford/msg/verification.idl
  afford/msg/memory.idl
)

# Time stamps of the headers (header only, idl/include).
target_include_directories(afford_msgs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

# Eigen conversions of the geometry types (header only).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(afford_msgs_eigen INTERFACE)
target_include_directories(afford_msgs_eigen INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(afford_msgs_eigen INTERFACE afford_msgs Eigen3::Eigen)
