#include <afford/robot/messages.hpp>

#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

#include <afford/msg/eigen_conversions.hpp>
#include <afford/msg/time.hpp>

namespace afford::robot {

TimedState timed_state_from_msg(const msg::RobotState& m, const RobotModel& model) {
  if (m.joint_names().size() != m.positions().size())
    throw std::invalid_argument(fmt::format("robot state: {} joint names but {} positions",
                                            m.joint_names().size(), m.positions().size()));
  std::unordered_map<std::string, double> by_name;
  for (size_t i = 0; i < m.joint_names().size(); ++i)
    by_name[m.joint_names()[i]] = m.positions()[i];
  TimedState s;
  s.t_ns = msg::to_ns(m.header().stamp());
  s.X_WS = msg::from_msg(m.X_WS());
  s.q.resize(model.dof());
  for (int j = 0; j < model.dof(); ++j) {
    const auto it = by_name.find(model.joint_names()[j]);
    if (it == by_name.end())
      throw std::invalid_argument(
          fmt::format("robot state: no joint '{}' of {}", model.joint_names()[j], model.name()));
    s.q[j] = it->second;
  }
  return s;
}

bool add_state_msg(RobotTracker& tracker, const msg::RobotState& m, std::string* why) {
  try {
    tracker.add(timed_state_from_msg(m, tracker.robot().model));
    return true;
  } catch (const std::invalid_argument& e) {
    if (why) *why = e.what();
    return false;
  }
}

}  // namespace afford::robot
