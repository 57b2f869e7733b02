#include <afford/robot/kinematics.hpp>

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace afford::robot {

RobotData::RobotData(const RobotModel& model)
    : R_BL(model.links().size(), Eigen::Matrix3d::Identity()),
      p_BL(model.links().size(), Eigen::Vector3d::Zero()),
      a_B(model.links().size(), Eigen::Vector3d::Zero()),
      subtree_mass(model.links().size(), 0.0),
      subtree_mc_B(model.links().size(), Eigen::Vector3d::Zero()) {}

double joint_value(const Link& l, const Eigen::VectorXd& q) {
  if (l.q_index < 0) return 0.0;
  const double v = q[l.q_index];
  return l.is_mimic ? l.mimic_multiplier * v + l.mimic_offset : v;
}

namespace {

// R * Rot(axis, angle), with the common axis-aligned cases done as a mix of two columns.
inline void rotate_about_axis(const Eigen::Matrix3d& R, const Eigen::Vector3d& axis, double angle,
                              Eigen::Matrix3d& out) {
  const double s = std::sin(angle), c = std::cos(angle);
  for (int k = 0; k < 3; ++k) {
    if (std::abs(axis[k]) == 1.0) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      const double sk = axis[k] * s;
      out.col(k) = R.col(k);
      out.col(i) = c * R.col(i) + sk * R.col(j);
      out.col(j) = c * R.col(j) - sk * R.col(i);
      return;
    }
  }
  out.noalias() = R * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

}  // namespace

void forward_kinematics(const RobotModel& model, RobotData& d, const Eigen::VectorXd& q, const Root& root) {
  if (q.size() != model.dof()) {
    throw std::invalid_argument(
        fmt::format("robot '{}': q has {} values, the model has {} joints", model.name(), q.size(), model.dof()));
  }
  if (!q.allFinite()) throw std::invalid_argument(fmt::format("robot '{}': q has a non-finite value", model.name()));
  const auto& links = model.links();
  d.mc_B.setZero();
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Link& l = links[i];
    if (l.parent < 0) {
      d.R_BL[i].setIdentity();
      d.p_BL[i].setZero();
    } else {
      const auto p = static_cast<std::size_t>(l.parent);
      const Eigen::Matrix3d R_BJ = d.R_BL[p] * l.X_PJ.linear();
      d.p_BL[i].noalias() = d.R_BL[p] * l.X_PJ.translation();
      d.p_BL[i] += d.p_BL[p];
      switch (l.joint_type) {
        case JointType::fixed: d.R_BL[i] = R_BJ; break;
        case JointType::revolute:
        case JointType::continuous:
          d.a_B[i].noalias() = R_BJ * l.axis_J;
          rotate_about_axis(R_BJ, l.axis_J, joint_value(l, q), d.R_BL[i]);
          break;
        case JointType::prismatic:
          d.a_B[i].noalias() = R_BJ * l.axis_J;
          d.R_BL[i] = R_BJ;
          d.p_BL[i] += d.a_B[i] * joint_value(l, q);
          break;
      }
    }
    if (l.mass > 0) d.mc_B += l.mass * (d.R_BL[i] * l.com_L + d.p_BL[i]);
  }
  d.root = root;
  // X_WB = X_WR * X_RB, X_RB = inverse of the root link's pose in B.
  Eigen::Isometry3d X_BR = Eigen::Isometry3d::Identity();
  X_BR.linear() = d.R_BL[static_cast<std::size_t>(root.link)];
  X_BR.translation() = d.p_BL[static_cast<std::size_t>(root.link)];
  d.X_WB = root.X_WR * X_BR.inverse();
  d.com_valid = false;
}

Eigen::Isometry3d frame_pose(const RobotData& d, int link) {
  Eigen::Isometry3d X_BL = Eigen::Isometry3d::Identity();
  X_BL.linear() = d.R_BL[static_cast<std::size_t>(link)];
  X_BL.translation() = d.p_BL[static_cast<std::size_t>(link)];
  return d.X_WB * X_BL;
}

Eigen::Vector3d center_of_mass(const RobotModel& model, RobotData& d) {
  return d.X_WB * (d.mc_B / model.total_mass());
}

void frame_jacobian(const RobotModel& model, const RobotData& d, int frame, Jacobian6& J,
                    const Eigen::Vector3d& p_LP_L) {
  J.setZero(6, model.dof());
  const auto f = static_cast<std::size_t>(frame);
  const Eigen::Vector3d p_BP = d.R_BL[f] * p_LP_L + d.p_BL[f];
  const int r = d.root.link;
  const auto& links = model.links();
  for (std::size_t j = 0; j < links.size(); ++j) {
    const Link& l = links[j];
    if (l.q_index < 0 || l.joint_type == JointType::fixed) continue;
    const bool moves_frame = model.is_ancestor(static_cast<int>(j), frame);
    const bool moves_root = model.is_ancestor(static_cast<int>(j), r);
    if (moves_frame == moves_root) continue;  // both or neither: no relative motion
    // With the root fixed, a joint on the root's path turns the rest of the robot the other way.
    const double sign = (moves_frame ? 1.0 : -1.0) * (l.is_mimic ? l.mimic_multiplier : 1.0);
    const Eigen::Vector3d& z = d.a_B[j];
    if (l.joint_type == JointType::prismatic) {
      J.block<3, 1>(0, l.q_index) += sign * z;
    } else {
      J.block<3, 1>(0, l.q_index) += sign * z.cross(p_BP - d.p_BL[j]);
      J.block<3, 1>(3, l.q_index) += sign * z;
    }
  }
  const Eigen::Matrix3d R_WB = d.X_WB.linear();
  J.topRows<3>() = R_WB * J.topRows<3>();
  J.bottomRows<3>() = R_WB * J.bottomRows<3>();
}

void com_jacobian(const RobotModel& model, RobotData& d, Jacobian3& J) {
  const auto& links = model.links();
  const std::size_t n = links.size();
  // Subtree sums, children before parents (reverse topological order).
  for (std::size_t i = 0; i < n; ++i) {
    d.subtree_mass[i] = links[i].mass;
    d.subtree_mc_B[i] = links[i].mass > 0 ? Eigen::Vector3d(links[i].mass * (d.R_BL[i] * links[i].com_L + d.p_BL[i]))
                                          : Eigen::Vector3d::Zero();
  }
  for (std::size_t i = n; i-- > 1;) {
    const int p = links[i].parent;
    if (p < 0) continue;
    d.subtree_mass[static_cast<std::size_t>(p)] += d.subtree_mass[i];
    d.subtree_mc_B[static_cast<std::size_t>(p)] += d.subtree_mc_B[i];
  }
  const double M = model.total_mass();
  const Eigen::Vector3d mc_total = d.subtree_mc_B[0];
  J.setZero(3, model.dof());
  const int r = d.root.link;
  for (std::size_t j = 0; j < n; ++j) {
    const Link& l = links[j];
    if (l.q_index < 0 || l.joint_type == JointType::fixed) continue;
    // The moving part: the joint's subtree, or with the root inside it, everything else (reversed).
    const bool root_inside = model.is_ancestor(static_cast<int>(j), r);
    const double m = root_inside ? M - d.subtree_mass[j] : d.subtree_mass[j];
    const Eigen::Vector3d mc = root_inside ? Eigen::Vector3d(mc_total - d.subtree_mc_B[j]) : d.subtree_mc_B[j];
    const double sign = (root_inside ? -1.0 : 1.0) * (l.is_mimic ? l.mimic_multiplier : 1.0) / M;
    const Eigen::Vector3d& z = d.a_B[j];
    if (l.joint_type == JointType::prismatic) {
      J.col(l.q_index) += sign * m * z;
    } else {
      J.col(l.q_index) += sign * z.cross(mc - m * d.p_BL[j]);
    }
  }
  J = d.X_WB.linear() * J;
  d.com_valid = true;
}

}  // namespace afford::robot
