#pragma once
// The simulated robot of afford-sim-robot: stands in double support at X_WS (stance frame in the
// world, robot::double_support_stance), left sole fixed; follows joint trajectories (linear between
// points, every joint within its URDF speed limit and position limits) or moves an end effector's
// TCP at a Cartesian velocity with its orientation held, using only the joints of that end
// effector's groups (damped least squares on its Jacobian). No DDS; step() advances time.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/robot/description.hpp>
#include <afford/robot/kinematics.hpp>

namespace afford::sim {

struct TrajectoryPoint {
  Eigen::VectorXd q;             ///< every joint (model order), within limits
  double time_from_start_s = 0;  ///< increasing
};

class RobotSim {
 public:
  enum class Motion { idle, trajectory, cartesian };

  /// speed_scale: fraction of the URDF joint speed limits used (a safe simulated robot, 0.5).
  RobotSim(const robot::Robot& robot, const Eigen::Isometry3d& X_WS, double speed_scale = 0.5);

  /// Follows the points (from the current configuration); throws std::invalid_argument for a
  /// wrong size, a non-finite value, a joint out of its limits or times that do not increase.
  void follow(std::vector<TrajectoryPoint> points);
  /// Moves the TCP of `end_effector` at v_W (m/s, world) for duration_s, orientation held, using
  /// the joints `joints` (model indices) only. Throws std::invalid_argument for an unknown end
  /// effector, a non-finite velocity or no joints.
  void move_cartesian(const std::string& end_effector, const Eigen::Vector3d& v_W,
                      double duration_s, const std::vector<int>& joints);
  /// Holds the current configuration.
  void stop();
  void step(double dt_s);

  Motion motion() const { return motion_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& qd() const { return qd_; }
  /// Sets the configuration at once (start-up, tests); clamped to the limits.
  void set_q(const Eigen::VectorXd& q);
  Eigen::Isometry3d X_WE(const std::string& end_effector) const;
  /// Every end effector's TCP in the world, in the description's order (one FK for all).
  std::vector<Eigen::Isometry3d> tcp_poses() const;
  const Eigen::Isometry3d& X_WS() const { return X_WS_; }
  /// True when the last Cartesian step could not follow the velocity (a limit or singularity).
  bool cartesian_blocked() const { return blocked_; }

 private:
  const robot::Robot& robot_;
  Eigen::Isometry3d X_WS_;
  robot::Root root_;
  double speed_scale_;
  Eigen::VectorXd q_, qd_, v_max_;
  mutable robot::RobotData data_;
  Motion motion_ = Motion::idle;
  // trajectory
  std::vector<TrajectoryPoint> points_;
  double t_ = 0;
  // cartesian
  int eef_ = -1;  // index into the description's end effectors
  Eigen::Vector3d v_W_ = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_WE_goal_ = Eigen::Isometry3d::Identity();
  double remaining_s_ = 0;
  std::vector<int> joints_;
  bool blocked_ = false;
};

}  // namespace afford::sim
