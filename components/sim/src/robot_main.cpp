// afford-sim-robot: the simulated robot standing at a stance pose. Follows joint trajectories
// (afford/robot/trajectory) within the URDF's speed and position limits, moves an end effector's
// TCP at a Cartesian velocity (afford/robot/cartesian_velocity, using that end effector's joint
// groups), and publishes the robot state with every TCP pose (afford/robot/state).
#include <mutex>

#include <afford/core/component.hpp>
#include <afford/core/log.hpp>
#include <afford/msg/eigen_conversions.hpp>
#include <afford/msg/robot_traits.hpp>
#include <afford/msg/time.hpp>
#include <afford/robot/description.hpp>
#include <afford/sim/robot_sim.hpp>

namespace {

namespace sim = afford::sim;
namespace rb = afford::robot;

const char* to_string(sim::RobotSim::Motion m) {
  switch (m) {
    case sim::RobotSim::Motion::idle:
      return "idle";
    case sim::RobotSim::Motion::trajectory:
      return "trajectory";
    case sim::RobotSim::Motion::cartesian:
      return "cartesian";
  }
  return "?";
}

class SimRobot final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    const auto robot_file = p.declare<std::string>("robot", afford::robot::bundled_robot_path(),
                                                   "robot description YAML");
    const auto stance = p.declare<std::vector<double>>(
        "stance", {0.0, 0.0, 0.0}, "stance frame in the world: x, y (m), yaw (deg)",
        {.sizes = {3}});
    rate_hz_ = p.declare<double>("rate_hz", 100.0, "simulation and state rate (Hz)",
                                 {.min = 1, .max = 2000});
    const double speed_scale =
        p.declare<double>("speed_scale", 0.5, "fraction of the URDF joint speed limits used",
                          {.min = 0.01, .max = 1});
    const auto posture = p.declare<std::vector<std::string>>(
        "posture", {}, "joints away from the rest posture at the start: name=value (rad or m)");
    const auto groups = p.declare<std::vector<std::string>>(
        "cartesian_groups", {"right_hand=torso,right_arm", "left_hand=torso,left_arm"},
        "joint groups that move each end effector in Cartesian motions (eef=group,group)");
    try {
      robot_ = std::make_unique<rb::Robot>(rb::Robot::load(robot_file));
    } catch (const rb::ModelError& e) {
      throw afford::ParameterError(e.what());
    }
    for (const auto& g : groups) {
      const auto eq = g.find('=');
      if (eq == std::string::npos)
        throw afford::ParameterError(fmt::format("cartesian_groups '{}': give eef=group,...", g));
      std::vector<int> joints;
      std::string rest = g.substr(eq + 1);
      for (size_t a = 0; a <= rest.size();) {
        const size_t b = std::min(rest.find(',', a), rest.size());
        const auto name = rest.substr(a, b - a);
        const auto it = robot_->description.groups.find(name);
        if (it == robot_->description.groups.end())
          throw afford::ParameterError(
              fmt::format("cartesian_groups '{}': no group '{}' in {}", g, name, robot_file));
        joints.insert(joints.end(), it->second.begin(), it->second.end());
        a = b + 1;
      }
      cartesian_joints_[g.substr(0, eq)] = joints;
    }
    Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
    X_WS.translation() = Eigen::Vector3d(stance[0], stance[1], 0.0);
    X_WS.linear() =
        Eigen::AngleAxisd(stance[2] * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    sim_ = std::make_unique<sim::RobotSim>(*robot_, X_WS, speed_scale);
    apply_posture(posture);
    state_pub_ =
        ctx.node().publish<afford::msg::RobotState>("afford/robot/state", afford::Qos::sensor(10));
    traj_sub_ = ctx.node().subscribe<afford::msg::JointTrajectory>(
        "afford/robot/trajectory",
        [this](const afford::msg::JointTrajectory& m) { on_trajectory(m); }, afford::Qos::events());
    cart_sub_ = ctx.node().subscribe<afford::msg::CartesianVelocity>(
        "afford/robot/cartesian_velocity",
        [this](const afford::msg::CartesianVelocity& m) { on_cartesian(m); },
        afford::Qos::events());
    AFFORD_LOG_INFO("{} ({} joints) standing at ({:.2f}, {:.2f}), yaw {:.0f} deg",
                    robot_->model.name(), robot_->model.dof(), stance[0], stance[1], stance[2]);
  }

  void run(afford::ComponentContext& ctx) override {
    const double dt = 1.0 / rate_hz_;
    afford::msg::RobotState st;
    st.header().frame_id("world");
    st.joint_names(robot_->model.joint_names());
    uint64_t seq = 0;
    ctx.every(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz_)), [&] {
      std::lock_guard lock(mutex_);
      sim_->step(dt);
      afford::msg::stamp(st.header(), seq++);
      st.X_WS(afford::msg::to_msg(sim_->X_WS()));
      st.positions(std::vector<double>(sim_->q().data(), sim_->q().data() + sim_->q().size()));
      st.velocities(std::vector<double>(sim_->qd().data(), sim_->qd().data() + sim_->qd().size()));
      st.end_effectors().clear();
      const auto poses = sim_->tcp_poses();
      for (size_t k = 0; k < poses.size(); ++k) {
        afford::msg::EndEffectorPose p;
        p.name(robot_->description.end_effectors[k].name);
        p.X_WE(afford::msg::to_msg(poses[k]));
        st.end_effectors().push_back(p);
      }
      st.motion(to_string(sim_->motion()));
      st.cartesian_blocked(sim_->cartesian_blocked());
      st.last_error(last_error_);
      state_pub_.publish(st);
    });
  }

 private:
  // The start posture: the rest posture with `name=value` joints (e.g. the head tilted down).
  void apply_posture(const std::vector<std::string>& posture) {
    Eigen::VectorXd q = sim_->q();
    try {
      const auto outside = rb::set_joint_values(robot_->model, q, posture);
      if (!outside.empty()) throw rb::ModelError(outside.front());
    } catch (const rb::ModelError& e) {
      throw afford::ParameterError(std::string("posture: ") + e.what());
    }
    sim_->set_q(q);
  }

  void refuse(const std::string& what) {
    AFFORD_LOG_WARN("command refused: {}", what);
    last_error_ = what;
  }

  void on_trajectory(const afford::msg::JointTrajectory& m) {
    std::lock_guard lock(mutex_);
    if (m.points().empty()) {
      sim_->stop();
      return;
    }
    const auto& names = robot_->model.joint_names();
    std::vector<int> index;
    for (const auto& n : m.joint_names()) {
      const auto it = std::find(names.begin(), names.end(), n);
      if (it == names.end()) return refuse(fmt::format("trajectory: no joint '{}'", n));
      index.push_back(static_cast<int>(it - names.begin()));
    }
    std::vector<sim::TrajectoryPoint> points;
    for (size_t i = 0; i < m.points().size(); ++i) {
      const auto& p = m.points()[i];
      if (p.positions().size() != index.size())
        return refuse(fmt::format("trajectory point {}: {} positions for {} joints", i,
                                  p.positions().size(), index.size()));
      sim::TrajectoryPoint tp{points.empty() ? sim_->q() : points.back().q, p.time_from_start_s()};
      for (size_t k = 0; k < index.size(); ++k) tp.q[index[k]] = p.positions()[k];
      points.push_back(tp);
    }
    try {
      sim_->follow(points);
      last_error_.clear();
    } catch (const std::invalid_argument& e) {
      refuse(e.what());
    }
  }

  void on_cartesian(const afford::msg::CartesianVelocity& m) {
    std::lock_guard lock(mutex_);
    const auto it = cartesian_joints_.find(m.end_effector());
    if (it == cartesian_joints_.end())
      return refuse(
          fmt::format("Cartesian motion of '{}': no cartesian_groups for it", m.end_effector()));
    try {
      sim_->move_cartesian(m.end_effector(), afford::msg::from_msg(m.linear_mps()), m.duration_s(),
                           it->second);
      last_error_.clear();
    } catch (const std::exception& e) {
      refuse(e.what());
    }
  }

  std::unique_ptr<rb::Robot> robot_;
  std::unique_ptr<sim::RobotSim> sim_;
  std::map<std::string, std::vector<int>> cartesian_joints_;
  double rate_hz_ = 100;
  std::mutex mutex_;
  std::string last_error_;
  afford::Publisher<afford::msg::RobotState> state_pub_;
  afford::Subscription traj_sub_, cart_sub_;
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(
      argc, argv, "afford-sim-robot",
      "Simulated robot: joint trajectories and Cartesian TCP motion within limits",
      [] { return std::make_unique<SimRobot>(); });
}
