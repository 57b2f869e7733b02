// afford robot look --view YAW,PITCH ...: a head scan. The neck moves through the views (a joint
// trajectory to the robot, afford/robot/trajectory), resting at each for --dwell seconds so that
// the head camera takes clouds from it, and the command ends when the robot reports the motion
// done (issue 18: the robot looks around before it believes what it saw).
#include "look_cmd.hpp"

#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <optional>

#include <fmt/format.h>

#include <afford/core/exit_codes.hpp>
#include <afford/core/node.hpp>
#include <afford/msg/robot_traits.hpp>
#include <afford/msg/time.hpp>

#include "cli_node.hpp"
#include "guarded.hpp"

namespace afford::cli {
namespace {

struct LookOptions {
  std::vector<std::string> views;  // "YAW,PITCH" (rad)
  std::string yaw_joint = "neck_yaw", pitch_joint = "neck_pitch";
  double dwell_s = 2.0, speed_rps = 0.5, wait_s = 10.0;
};

struct View {
  double yaw, pitch;
};

std::vector<View> parse_views(const std::vector<std::string>& texts) {
  std::vector<View> out;
  for (const auto& t : texts) {
    View v{};
    char extra = 0;
    if (std::sscanf(t.c_str(), "%lf,%lf%c", &v.yaw, &v.pitch, &extra) != 2 ||
        !std::isfinite(v.yaw) || !std::isfinite(v.pitch))
      throw std::invalid_argument(fmt::format("view '{}': give YAW,PITCH in rad", t));
    out.push_back(v);
  }
  return out;
}

// The neck's trajectory from where it is: to each view at speed_rps, then resting dwell_s there.
msg::JointTrajectory scan_trajectory(const LookOptions& o, const std::vector<View>& views,
                                     View from) {
  msg::JointTrajectory tr;
  tr.joint_names({o.yaw_joint, o.pitch_joint});
  double t = 0;
  for (const auto& v : views) {
    const double move = std::max(std::abs(v.yaw - from.yaw), std::abs(v.pitch - from.pitch));
    for (const double dt : {move / o.speed_rps + 0.1, o.dwell_s}) {
      msg::JointTrajectoryPoint p;
      p.positions({v.yaw, v.pitch});
      p.time_from_start_s(t += dt);
      tr.points().push_back(p);
    }
    from = v;
  }
  return tr;
}

struct RobotWatch {
  std::mutex m;
  std::condition_variable cv;
  std::optional<msg::RobotState> last;
  bool moved = false;  // the trajectory was seen under way
};

std::optional<View> neck_of(const msg::RobotState& s, const LookOptions& o) {
  std::optional<double> yaw, pitch;
  for (size_t i = 0; i < s.joint_names().size() && i < s.positions().size(); ++i) {
    if (s.joint_names()[i] == o.yaw_joint) yaw = s.positions()[i];
    if (s.joint_names()[i] == o.pitch_joint) pitch = s.positions()[i];
  }
  if (!yaw || !pitch) return std::nullopt;
  return View{*yaw, *pitch};
}

int look(const LookOptions& o, int domain, const std::atomic<bool>& stop) {
  const auto views = parse_views(o.views);
  Node node(cli_node_options(domain));
  RobotWatch w;
  auto sub = node.subscribe<msg::RobotState>(
      "afford/robot/state",
      [&](const msg::RobotState& s) {
        std::lock_guard lock(w.m);
        w.last = s;
        w.moved |= s.motion() == "trajectory";
        w.cv.notify_all();
      },
      Qos::sensor(10));
  auto pub = node.publish<msg::JointTrajectory>("afford/robot/trajectory", Qos::events());
  std::unique_lock lock(w.m);
  const auto until = [&](double s, auto pred) { return wait_until(w.cv, lock, s, stop, pred); };
  if (!until(o.wait_s, [&] { return w.last.has_value(); }) ||
      !pub.wait_for_subscriptions(1, std::chrono::seconds(1))) {
    fmt::print(stderr, "afford robot look: no robot on the domain within {:.0f} s\n", o.wait_s);
    return kExitFailure;
  }
  const auto from = neck_of(*w.last, o);
  if (!from) {
    fmt::print(stderr, "afford robot look: the robot has no joints '{}' and '{}'\n", o.yaw_joint,
               o.pitch_joint);
    return kExitFailure;
  }
  const auto tr = scan_trajectory(o, views, *from);
  const double total_s = tr.points().back().time_from_start_s();
  fmt::print("head scan: {} views, {:.1f} s\n", views.size(), total_s);
  pub.publish(tr);
  const bool done =
      until(total_s + o.wait_s, [&] { return w.moved && w.last->motion() != "trajectory"; });
  if (!done) {
    fmt::print(stderr, "afford robot look: {}\n",
               stop ? "stopped" : "the robot did not finish the scan in time");
    return kExitFailure;
  }
  const auto at = neck_of(*w.last, o);
  fmt::print("head scan done: neck at yaw {:.3f}, pitch {:.3f} rad\n", at->yaw, at->pitch);
  return kExitOk;
}

}  // namespace

void add_look_command(CLI::App& app, int& rc, const std::atomic<bool>& stop, const int& domain) {
  auto* robot = app.get_subcommand("robot");
  auto o = std::make_shared<LookOptions>();
  auto* l = robot->add_subcommand(
      "look", "a head scan: the neck through views, resting at each, until the robot is done");
  l->add_option("--view", o->views, "YAW,PITCH of the neck (rad), repeatable, in order")
      ->required();
  l->add_option("--dwell", o->dwell_s, "seconds at each view")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  l->add_option("--speed", o->speed_rps, "neck speed between views (rad/s)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  l->add_option("--yaw-joint", o->yaw_joint)->capture_default_str();
  l->add_option("--pitch-joint", o->pitch_joint)->capture_default_str();
  l->add_option("--wait", o->wait_s, "seconds to wait for the robot")->capture_default_str();
  l->callback([o, &rc, &stop, &domain] {
    rc = guarded<>("afford robot look", [&] { return look(*o, domain, stop); });
  });
}

}  // namespace afford::cli
