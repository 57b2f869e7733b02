#include <afford/ik/messages.hpp>

#include <stdexcept>

#include <fmt/format.h>

#include <afford/affordances/messages.hpp>
#include <afford/msg/eigen_conversions.hpp>

namespace afford::ik {

msg::IkRequest to_msg(const Request& r) {
  msg::IkRequest m;
  for (const auto& t : r.targets) {
    msg::IkTarget x;
    x.end_effector(t.end_effector);
    x.name(t.name);
    x.tsr(affordances::to_msg(t.tsr));
    for (const auto& h : t.pose_hints) x.pose_hints().push_back(msg::to_msg(h));
    m.targets().push_back(std::move(x));
  }
  m.stability_margin_m(r.stability_margin_m);
  m.time_budget_s(r.time_budget_s);
  for (const auto& s : r.extra_seeds) m.seeds().emplace_back(s.data(), s.data() + s.size());
  m.initial(std::vector<double>(r.initial.data(), r.initial.data() + r.initial.size()));
  return m;
}

Request from_msg(const msg::IkRequest& m, int dof) {
  Request r;
  for (const auto& t : m.targets()) {
    Target x;
    x.end_effector = t.end_effector();
    x.name = t.name().empty() ? t.end_effector() : t.name();
    x.tsr = affordances::from_msg(t.tsr());
    for (const auto& h : t.pose_hints()) x.pose_hints.push_back(msg::from_msg(h));
    r.targets.push_back(std::move(x));
  }
  if (m.stability_margin_m() > 0) r.stability_margin_m = m.stability_margin_m();
  if (m.time_budget_s() > 0) r.time_budget_s = m.time_budget_s();
  const auto configuration = [dof](const std::vector<double>& v, const char* what) {
    if (static_cast<int>(v.size()) != dof)
      throw std::invalid_argument(
          fmt::format("{} has {} values, the robot {} joints", what, v.size(), dof));
    return Eigen::Map<const Eigen::VectorXd>(v.data(), dof).eval();
  };
  for (const auto& s : m.seeds()) r.extra_seeds.push_back(configuration(s, "a seed"));
  if (!m.initial().empty()) r.initial = configuration(m.initial(), "the initial configuration");
  return r;
}

}  // namespace afford::ik
