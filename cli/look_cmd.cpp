// afford robot look --view YAW,PITCH[,TORSO] ...: a head scan. The neck moves through the views (a
// joint trajectory to the robot, afford/robot/trajectory), resting at each for --dwell seconds so
// that the head camera takes clouds from it, and the command ends when the robot reports the motion
// done (issue 18: the robot looks around before it believes what it saw). A view's third value
// bends the torso too (its pitch joint): what lies at the robot's feet is out of the neck's range.
#include "look_cmd.hpp"

#include <algorithm>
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
#include "validators.hpp"

namespace afford::cli {
namespace {

struct LookOptions {
  std::vector<std::string> views;  // "YAW,PITCH[,TORSO]" (rad)
  std::string yaw_joint = "neck_yaw", pitch_joint = "neck_pitch", torso_joint = "torso_pitch";
  double dwell_s = 2.0, speed_rps = 0.5, wait_s = 10.0;
};

struct View {
  double yaw, pitch;
  std::optional<double> torso;  // none: the torso stays as it is
};

std::vector<View> parse_views(const std::vector<std::string>& texts) {
  std::vector<View> out;
  for (const auto& t : texts) {
    View v{};
    double torso = 0;
    char extra = 0;
    const int n = std::sscanf(t.c_str(), "%lf,%lf,%lf%c", &v.yaw, &v.pitch, &torso, &extra);
    if ((n != 2 && n != 3) || !std::isfinite(v.yaw) || !std::isfinite(v.pitch) ||
        !std::isfinite(torso))
      throw std::invalid_argument(fmt::format("view '{}': give YAW,PITCH[,TORSO] in rad", t));
    if (n == 3) v.torso = torso;
    out.push_back(v);
  }
  return out;
}

// The neck's (and the torso's, where a view bends it) trajectory from where it is: to each view at
// speed_rps, then resting dwell_s there.
msg::JointTrajectory scan_trajectory(const LookOptions& o, const std::vector<View>& views,
                                     View from) {
  const bool torso = std::any_of(views.begin(), views.end(), [](const View& v) { return v.torso; });
  msg::JointTrajectory tr;
  tr.joint_names(torso ? std::vector<std::string>{o.yaw_joint, o.pitch_joint, o.torso_joint}
                       : std::vector<std::string>{o.yaw_joint, o.pitch_joint});
  double t = 0;
  for (View v : views) {
    v.torso = v.torso.value_or(from.torso.value_or(0.0));
    const double move = std::max({std::abs(v.yaw - from.yaw), std::abs(v.pitch - from.pitch),
                                  std::abs(*v.torso - from.torso.value_or(0.0))});
    for (const double dt : {move / o.speed_rps + 0.1, o.dwell_s}) {
      msg::JointTrajectoryPoint p;
      p.positions(torso ? std::vector<double>{v.yaw, v.pitch, *v.torso}
                        : std::vector<double>{v.yaw, v.pitch});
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

// The neck's joints (and the torso's, where the robot has it) in a robot state.
std::optional<View> neck_of(const msg::RobotState& s, const LookOptions& o) {
  std::optional<double> yaw, pitch, torso;
  for (size_t i = 0; i < s.joint_names().size() && i < s.positions().size(); ++i) {
    if (s.joint_names()[i] == o.yaw_joint) yaw = s.positions()[i];
    if (s.joint_names()[i] == o.pitch_joint) pitch = s.positions()[i];
    if (s.joint_names()[i] == o.torso_joint) torso = s.positions()[i];
  }
  if (!yaw || !pitch) return std::nullopt;
  return View{*yaw, *pitch, torso};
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
  if (!from->torso &&
      std::any_of(views.begin(), views.end(), [](const View& v) { return v.torso; })) {
    fmt::print(stderr, "afford robot look: a view bends the torso, the robot has no joint '{}'\n",
               o.torso_joint);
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
  fmt::print("head scan done: neck at yaw {:.3f}, pitch {:.3f} rad{}\n", at->yaw, at->pitch,
             at->torso ? fmt::format(", torso at {:.3f} rad", *at->torso) : "");
  return kExitOk;
}

}  // namespace

void add_look_command(CLI::App& app, int& rc, const std::atomic<bool>& stop, const int& domain) {
  auto* robot = app.get_subcommand("robot");
  auto o = std::make_shared<LookOptions>();
  auto* l = robot->add_subcommand(
      "look", "a head scan: the neck through views, resting at each, until the robot is done");
  l->add_option("--view", o->views,
                "YAW,PITCH of the neck (rad), repeatable, in order; YAW,PITCH,TORSO also bends the "
                "torso (--torso-joint)")
      ->required();
  l->add_option("--dwell", o->dwell_s, "seconds at each view")
      ->check(kSeconds)
      ->capture_default_str();
  l->add_option("--speed", o->speed_rps, "neck speed between views (rad/s)")
      ->check(finite_range(0.01, 10, "a speed in rad/s"))
      ->capture_default_str();
  l->add_option("--yaw-joint", o->yaw_joint)->capture_default_str();
  l->add_option("--pitch-joint", o->pitch_joint)->capture_default_str();
  l->add_option("--torso-joint", o->torso_joint)->capture_default_str();
  l->add_option("--wait", o->wait_s, "seconds to wait for the robot")
      ->check(kSeconds)
      ->capture_default_str();
  l->callback([o, &rc, &stop, &domain] {
    rc = guarded<>("afford robot look", [&] { return look(*o, domain, stop); });
  });
}

}  // namespace afford::cli
