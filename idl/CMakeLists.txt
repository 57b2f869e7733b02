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
)
