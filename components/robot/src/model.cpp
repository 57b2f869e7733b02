#include <afford/robot/model.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>

namespace afford::robot {
namespace {

// urdfdom reports what is wrong through console_bridge; collect it for the exception message.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

std::mutex g_parse_mutex;  // console_bridge's handler is global

Eigen::Isometry3d to_iso(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}

uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a 64-bit offset basis
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;  // FNV prime
  }
  return h;
}

}  // namespace

RobotModel RobotModel::from_urdf_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ModelError(fmt::format("cannot read URDF file '{}'", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return from_urdf_string(ss.str(), path);
}

RobotModel RobotModel::from_urdf_string(const std::string& xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr urdf;
  {
    std::lock_guard lock(g_parse_mutex);
    CollectingHandler handler;
    console_bridge::useOutputHandler(&handler);
    urdf = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
    if (!urdf) {
      std::string why;
      for (const auto& m : handler.messages) why += (why.empty() ? "" : "; ") + m;
      throw ModelError(
          fmt::format("{}: not a valid URDF: {}", source, why.empty() ? "parse error" : why));
    }
  }
  RobotModel m;
  m.name_ = urdf->getName();
  m.source_ = source;
  m.urdf_hash_ = fnv1a(xml);
  const auto root = urdf->getRoot();
  if (!root) throw ModelError(fmt::format("{}: the URDF has no root link", source));

  struct Pending {
    urdf::LinkConstSharedPtr link;
    int parent;
  };
  std::vector<Pending> stack{{root, -1}};
  std::vector<std::pair<int, std::shared_ptr<urdf::JointMimic>>> mimics;
  while (!stack.empty()) {
    auto [ul, parent] = stack.back();
    stack.pop_back();
    Link l;
    l.name = ul->name;
    l.parent = parent;
    if (const auto& j = ul->parent_joint) {
      l.joint_name = j->name;
      l.X_PJ = to_iso(j->parent_to_joint_origin_transform);
      Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
      switch (j->type) {
        case urdf::Joint::REVOLUTE:
          l.joint_type = JointType::revolute;
          break;
        case urdf::Joint::CONTINUOUS:
          l.joint_type = JointType::continuous;
          break;
        case urdf::Joint::PRISMATIC:
          l.joint_type = JointType::prismatic;
          break;
        default:
          l.joint_type = JointType::fixed;
          break;  // fixed; floating/planar as fixed, as KDL does
      }
      if (l.joint_type != JointType::fixed) {
        if (axis.norm() < 1e-9) {
          throw ModelError(fmt::format("{}: joint '{}' has a zero axis", source, j->name));
        }
        l.axis_J = axis.normalized();
        if (j->mimic) {
          l.is_mimic = true;
          l.mimic_multiplier = j->mimic->multiplier;
          l.mimic_offset = j->mimic->offset;
          mimics.emplace_back(static_cast<int>(m.links_.size()), j->mimic);
        } else {
          JointLimits lim;
          if (l.joint_type != JointType::continuous) {
            if (!j->limits) {
              throw ModelError(
                  fmt::format("{}: joint '{}' ({}) has no <limit>", source, j->name,
                              l.joint_type == JointType::revolute ? "revolute" : "prismatic"));
            }
            lim.lower = j->limits->lower;
            lim.upper = j->limits->upper;
            if (!(lim.lower <= lim.upper)) {
              throw ModelError(fmt::format("{}: joint '{}' has lower limit {} above upper limit {}",
                                           source, j->name, lim.lower, lim.upper));
            }
          }
          if (j->limits) {
            if (j->limits->velocity > 0) lim.velocity = j->limits->velocity;
            if (j->limits->effort > 0) lim.effort = j->limits->effort;
          }
          l.q_index = static_cast<int>(m.joint_names_.size());
          m.joint_index_[j->name] = l.q_index;
          m.joint_names_.push_back(j->name);
          m.limits_.push_back(lim);
        }
      }
    }
    if (const auto& in = ul->inertial) {
      if (!std::isfinite(in->mass) || in->mass < 0) {
        throw ModelError(
            fmt::format("{}: link '{}' has an invalid mass {}", source, ul->name, in->mass));
      }
      const Eigen::Isometry3d X_LI = to_iso(in->origin);
      Eigen::Matrix3d I;
      I << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
      l.mass = in->mass;
      l.com_L = X_LI.translation();
      l.inertia_L = X_LI.linear() * I * X_LI.linear().transpose();
      if (!I.allFinite())
        throw ModelError(fmt::format("{}: link '{}' has a non-finite inertia", source, ul->name));
    }
    for (const auto& c : ul->collision_array) {
      if (!c || !c->geometry) continue;
      CollisionShape s;
      s.X_LS = to_iso(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*c->geometry);
          s.kind = CollisionShape::Kind::box;
          s.size = {b.dim.x, b.dim.y, b.dim.z};
          break;
        }
        case urdf::Geometry::SPHERE:
          s.kind = CollisionShape::Kind::sphere;
          s.size = {static_cast<const urdf::Sphere&>(*c->geometry).radius, 0, 0};
          break;
        case urdf::Geometry::CYLINDER: {
          const auto& cy = static_cast<const urdf::Cylinder&>(*c->geometry);
          s.kind = CollisionShape::Kind::cylinder;
          s.size = {cy.radius, cy.length, 0};
          break;
        }
        default:
          continue;  // meshes: no mesh files are read (the description may give primitives instead)
      }
      l.collision.push_back(s);
    }
    l.R_PJ = l.X_PJ.linear();
    l.p_PJ = l.X_PJ.translation();
    l.R_PJ_is_identity = l.R_PJ.isIdentity(1e-15);
    for (int k = 0; k < 3; ++k) {
      if (std::abs(std::abs(l.axis_J[k]) - 1.0) < 1e-15) {
        l.axis_k = k;
        l.axis_sign = l.axis_J[k] > 0 ? 1.0 : -1.0;
        l.axis_J = l.axis_sign * Eigen::Vector3d::Unit(k);  // exactly axis-aligned
      }
    }
    const int index = static_cast<int>(m.links_.size());
    m.link_index_[l.name] = index;
    m.total_mass_ += l.mass;
    m.links_.push_back(std::move(l));
    // Reverse so that children keep their URDF order when popped.
    for (auto it = ul->child_links.rbegin(); it != ul->child_links.rend(); ++it)
      stack.push_back({*it, index});
  }
  for (const auto& [li, mimic] : mimics) {
    auto it = m.joint_index_.find(mimic->joint_name);
    if (it == m.joint_index_.end()) {
      throw ModelError(fmt::format("{}: joint '{}' mimics '{}', which is not an independent joint",
                                   source, m.links_[static_cast<std::size_t>(li)].joint_name,
                                   mimic->joint_name));
    }
    m.links_[static_cast<std::size_t>(li)].q_index = it->second;
  }
  if (m.total_mass_ <= 0) {
    throw ModelError(
        fmt::format("{}: no link has an <inertial> with mass: the CoM is undefined", source));
  }
  // Which links the tree walk must compute: the root, moving links, and fixed links that have a
  // moving link below them. The others (fixed leaves) are lazy.
  std::vector<bool> needed(m.links_.size(), false);
  needed[0] = true;
  for (std::size_t i = m.links_.size(); i-- > 1;) {
    if (m.links_[i].joint_type != JointType::fixed) needed[i] = true;
    if (needed[i]) needed[static_cast<std::size_t>(m.links_[i].parent)] = true;
  }
  for (std::size_t i = 0; i < m.links_.size(); ++i) {
    const Link& l = m.links_[i];
    KinematicStep st{l.R_PJ,
                     l.p_PJ,
                     l.axis_J,
                     l.com_L,
                     l.mass,
                     l.axis_sign,
                     l.mimic_multiplier,
                     l.mimic_offset,
                     l.parent,
                     l.q_index,
                     l.joint_type,
                     l.axis_k,
                     l.R_PJ_is_identity,
                     l.is_mimic,
                     !needed[i],
                     static_cast<int>(i),
                     Eigen::Isometry3d::Identity()};
    if (st.lazy) {
      const KinematicStep& parent = m.steps_[static_cast<std::size_t>(l.parent)];
      st.anchor = parent.lazy ? parent.anchor : l.parent;
      st.X_AL = (parent.lazy ? parent.X_AL : Eigen::Isometry3d::Identity()) * l.X_PJ;
      // Merge the mass into the anchor: combined CoM in the anchor's frame.
      if (l.mass > 0) {
        KinematicStep& a = m.steps_[static_cast<std::size_t>(st.anchor)];
        const Eigen::Vector3d c = st.X_AL * l.com_L;
        a.com_L = (a.mass * a.com_L + l.mass * c) / (a.mass + l.mass);
        a.mass += l.mass;
      }
      st.mass = 0;
    }
    m.steps_.push_back(st);
  }
  const std::size_t n = m.links_.size();
  m.ancestor_.assign(n, std::vector<bool>(n, false));
  for (std::size_t b = 0; b < n; ++b) {
    for (int a = static_cast<int>(b); a >= 0; a = m.links_[static_cast<std::size_t>(a)].parent) {
      m.ancestor_[static_cast<std::size_t>(a)][b] = true;
    }
  }
  return m;
}

int RobotModel::link_index(const std::string& name) const {
  auto it = link_index_.find(name);
  if (it == link_index_.end()) {
    throw ModelError(
        fmt::format("robot '{}' ({}) has no link or frame '{}'", name_, source_, name));
  }
  return it->second;
}

std::optional<int> RobotModel::find_link(const std::string& name) const {
  auto it = link_index_.find(name);
  if (it == link_index_.end()) return std::nullopt;
  return it->second;
}

int RobotModel::joint_index(const std::string& name) const {
  auto it = joint_index_.find(name);
  if (it == joint_index_.end()) {
    throw ModelError(
        fmt::format("robot '{}' ({}) has no independent joint '{}'", name_, source_, name));
  }
  return it->second;
}

Eigen::VectorXd RobotModel::neutral() const {
  Eigen::VectorXd q(dof());
  for (int i = 0; i < dof(); ++i) {
    const auto& l = limits_[static_cast<std::size_t>(i)];
    q[i] = std::isfinite(l.lower) && std::isfinite(l.upper) ? 0.5 * (l.lower + l.upper) : 0.0;
  }
  return q;
}

bool RobotModel::is_ancestor(int a, int b) const {
  return ancestor_[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)];
}

}  // namespace afford::robot
