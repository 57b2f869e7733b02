#pragma once
// IK requests and results as the IDL messages (afford/msg/ik.idl); for processes and tools only.
#include <afford/msg/ik.h>
#include <afford/ik/ik.hpp>

namespace afford::ik {

msg::IkObstacle to_msg(const Obstacle& o);
/// Throws std::invalid_argument for an unknown shape, a non-finite pose or a negative size.
Obstacle from_msg(const msg::IkObstacle& m);

msg::IkRequest to_msg(const Request& r);
/// dof: the robot's joint count (seeds and the initial configuration must have it). Throws
/// std::invalid_argument naming what is wrong (bounds, sizes, non-finite values).
Request from_msg(const msg::IkRequest& m, int dof);

}  // namespace afford::ik
