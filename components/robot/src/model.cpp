#include <afford/robot/model.hpp>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <mutex>
#include <set>

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>

#include <afford/core/files.hpp>

namespace afford::robot {
namespace {

// urdfdom reports what is wrong through console_bridge; collect it for the exception message.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> messages;
  std::vector<std::string> errors;  // some of them urdfdom logs and goes on without the part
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
  try {
    return from_urdf_string(files::read_input(path, files::kMaxUrdfBytes, "URDF file"), path);
  } catch (const files::FileError& e) {
    throw ModelError(e.what());
  }
}

namespace {

// XML nesting deeper than this is refused before parsing: the XML parser under urdfdom recurses
// per level and overflowed the stack at 40,000 levels. A URDF nests 4-5 levels (robot, link,
// visual, geometry, box); 100 leaves room for anything hand-written.
constexpr int kMaxXmlDepth = 100;

// The deepest element nesting of an XML text (comments, declarations and CDATA not counted), and
// the line where it first goes past kMaxXmlDepth (0: it does not).
int too_deep_at_line(const std::string& xml) {
  int depth = 0, line = 1;
  for (std::size_t i = 0; i < xml.size(); ++i) {
    if (xml[i] == '\n') ++line;
    if (xml[i] != '<' || i + 1 >= xml.size()) continue;
    const char next = xml[i + 1];
    if (next == '/') {
      --depth;
    } else if (next != '!' && next != '?') {
      // An element: a self-closing one ("<a/>") does not nest.
      const std::size_t end = xml.find('>', i);
      const bool closes = end != std::string::npos && end > i && xml[end - 1] == '/';
      if (!closes && ++depth > kMaxXmlDepth) return line;
    }
  }
  return 0;
}

// One tree: every link a child of at most one joint (urdfdom keeps the last parent and lists the
// child under both, so the link came twice), and every link reached from the root (a cycle or a
// second tree beside it was dropped without a word).
void check_tree(const urdf::ModelInterface& urdf, const std::string& source) {
  std::map<std::string, std::string> parent_joint;  // child link -> joint
  for (const auto& [name, j] : urdf.joints_) {
    const auto [it, fresh] = parent_joint.emplace(j->child_link_name, name);
    if (!fresh)
      throw ModelError(fmt::format("{}: link '{}' has two parents (joints '{}' and '{}')", source,
                                   j->child_link_name, it->second, name));
  }
  std::set<std::string> reached;
  std::vector<urdf::LinkConstSharedPtr> stack{urdf.getRoot()};
  while (!stack.empty() && stack.back()) {
    const auto l = stack.back();
    stack.pop_back();
    reached.insert(l->name);
    for (const auto& c : l->child_links) stack.push_back(c);
  }
  std::vector<std::string> apart;
  for (const auto& [name, l] : urdf.links_)
    if (!reached.count(name)) apart.push_back(name);
  if (!apart.empty())
    throw ModelError(fmt::format(
        "{}: links not connected to the root '{}' (a cycle, or a second tree): {}", source,
        urdf.getRoot() ? urdf.getRoot()->name : std::string("?"), fmt::join(apart, ", ")));
}

// The links of a cycle own each other (urdfdom's child links are shared pointers): a refused
// model lets go of them, or it outlives the error (LeakSanitizer found it through fuzz_urdf).
void release_links(const urdf::ModelInterfaceSharedPtr& urdf) {
  if (!urdf) return;
  for (const auto& [name, l] : urdf->links_) {
    l->child_links.clear();
    l->child_joints.clear();
  }
}

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, const std::string& source) {
  std::lock_guard lock(g_parse_mutex);
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  // An <inertial> whose mass is "nan" is logged and dropped (the link weighed nothing): an
  // error urdfdom went on after is an error here.
  if (!urdf || !handler.errors.empty()) {
    std::string why;
    for (const auto& m : urdf ? handler.errors : handler.messages)
      why += (why.empty() ? "" : "; ") + m;
    release_links(urdf);
    throw ModelError(
        fmt::format("{}: not a valid URDF: {}", source, why.empty() ? "parse error" : why));
  }
  try {
    check_tree(*urdf, source);
  } catch (const ModelError&) {
    release_links(urdf);
    throw;
  }
  return urdf;
}

JointType joint_type(int urdf_type) {
  switch (urdf_type) {
    case urdf::Joint::REVOLUTE:
      return JointType::revolute;
    case urdf::Joint::CONTINUOUS:
      return JointType::continuous;
    case urdf::Joint::PRISMATIC:
      return JointType::prismatic;
    default:
      return JointType::fixed;  // fixed; floating/planar as fixed, as KDL does
  }
}

JointLimits joint_limits(const urdf::Joint& j, JointType type, const std::string& source) {
  JointLimits lim;
  if (type != JointType::continuous) {
    if (!j.limits) {
      throw ModelError(fmt::format("{}: joint '{}' ({}) has no <limit>", source, j.name,
                                   type == JointType::revolute ? "revolute" : "prismatic"));
    }
    lim.lower = j.limits->lower;
    lim.upper = j.limits->upper;
    if (!(lim.lower <= lim.upper)) {
      throw ModelError(fmt::format("{}: joint '{}' has lower limit {} above upper limit {}", source,
                                   j.name, lim.lower, lim.upper));
    }
  }
  if (j.limits) {
    if (j.limits->velocity > 0) lim.velocity = j.limits->velocity;
    if (j.limits->effort > 0) lim.effort = j.limits->effort;
  }
  return lim;
}

void read_inertial(const urdf::Link& ul, Link& l, const std::string& source) {
  const auto& in = ul.inertial;
  if (!in) return;
  if (!std::isfinite(in->mass) || in->mass < 0) {
    throw ModelError(
        fmt::format("{}: link '{}' has an invalid mass {}", source, ul.name, in->mass));
  }
  const Eigen::Isometry3d X_LI = to_iso(in->origin);
  Eigen::Matrix3d I;
  I << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
  l.mass = in->mass;
  l.com_L = X_LI.translation();
  l.inertia_L = X_LI.linear() * I * X_LI.linear().transpose();
  if (!I.allFinite())
    throw ModelError(fmt::format("{}: link '{}' has a non-finite inertia", source, ul.name));
}

// A collision shape's sizes must be finite and not negative (a negative box is no box).
void check_sizes(const CollisionShape& s, const std::string& link, const std::string& source) {
  if (!s.size.allFinite() || (s.size.array() < 0).any())
    throw ModelError(fmt::format("{}: link '{}' has a collision shape of size ({}, {}, {})", source,
                                 link, s.size.x(), s.size.y(), s.size.z()));
  if (!s.X_LS.matrix().allFinite())
    throw ModelError(
        fmt::format("{}: link '{}' has a collision origin that is not finite", source, link));
}

void read_collisions(const urdf::Link& ul, Link& l, const std::string& source) {
  for (const auto& c : ul.collision_array) {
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
    check_sizes(s, ul.name, source);
    l.collision.push_back(s);
  }
}

// The cached parts of the joint frame the tree walk uses: its rotation, translation, and an axis
// along x, y or z made exact.
void cache_joint_frame(Link& l) {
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
}

// Which links the tree walk must compute: the root, moving links, and fixed links that have a
// moving link below them. The others (fixed leaves) are lazy.
std::vector<bool> needed_links(const std::vector<Link>& links) {
  std::vector<bool> needed(links.size(), false);
  needed[0] = true;
  for (std::size_t i = links.size(); i-- > 1;) {
    if (links[i].joint_type != JointType::fixed) needed[i] = true;
    if (needed[i]) needed[static_cast<std::size_t>(links[i].parent)] = true;
  }
  return needed;
}

KinematicStep step_of(const Link& l, int index, bool lazy) {
  return KinematicStep{l.R_PJ,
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
                       lazy,
                       index,
                       Eigen::Isometry3d::Identity()};
}

// The size of each link's subtree (itself included). The links are in depth-first pre-order, a
// parent before its children and a subtree contiguous: link a is b or above it when
// a <= b < a + size[a]. Linear in the links (a table of ancestors was quadratic: 68 s for a chain
// of 50,000 links).
std::vector<int> subtree_sizes(const std::vector<Link>& links) {
  std::vector<int> size(links.size(), 1);
  for (std::size_t i = links.size(); i-- > 1;)
    size[static_cast<std::size_t>(links[i].parent)] += size[i];
  return size;
}

}  // namespace

RobotModel RobotModel::from_urdf_string(const std::string& xml, const std::string& source) {
  if (xml.size() > files::kMaxUrdfBytes)
    throw ModelError(fmt::format("{}: {} bytes, more than a URDF may have ({})", source, xml.size(),
                                 files::kMaxUrdfBytes));
  if (const int line = too_deep_at_line(xml))
    throw ModelError(
        fmt::format("{}:{}: XML nested more than {} elements deep", source, line, kMaxXmlDepth));
  const auto urdf = parse_urdf(xml, source);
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
      if (const auto mimic = m.add_joint(*j, l, source))
        mimics.emplace_back(static_cast<int>(m.links_.size()), mimic);
    }
    read_inertial(*ul, l, source);
    read_collisions(*ul, l, source);
    cache_joint_frame(l);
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
  m.build_steps();
  m.subtree_size_ = subtree_sizes(m.links_);
  return m;
}

std::shared_ptr<urdf::JointMimic> RobotModel::add_joint(const urdf::Joint& j, Link& l,
                                                        const std::string& source) {
  l.joint_name = j.name;
  l.X_PJ = to_iso(j.parent_to_joint_origin_transform);
  if (!l.X_PJ.matrix().allFinite())
    throw ModelError(
        fmt::format("{}: joint '{}' has an origin that is not finite", source, j.name));
  l.joint_type = joint_type(j.type);
  if (l.joint_type == JointType::fixed) return nullptr;
  const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
  // A huge axis' norm overflows (1e200^2): the normalized axis would be NaN.
  if (!axis.allFinite() || !std::isfinite(axis.norm()) || axis.norm() < 1e-9)
    throw ModelError(
        fmt::format("{}: joint '{}' has the axis ({}, {}, {}): give a finite, non-zero one", source,
                    j.name, axis.x(), axis.y(), axis.z()));
  l.axis_J = axis.normalized();
  if (j.mimic) {
    l.is_mimic = true;
    l.mimic_multiplier = j.mimic->multiplier;
    l.mimic_offset = j.mimic->offset;
    return j.mimic;
  }
  l.q_index = static_cast<int>(joint_names_.size());
  joint_index_[j.name] = l.q_index;
  joint_names_.push_back(j.name);
  limits_.push_back(joint_limits(j, l.joint_type, source));
  return nullptr;
}

void RobotModel::build_steps() {
  const std::vector<bool> needed = needed_links(links_);
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const Link& l = links_[i];
    KinematicStep st = step_of(l, static_cast<int>(i), !needed[i]);
    if (st.lazy) {
      const KinematicStep& parent = steps_[static_cast<std::size_t>(l.parent)];
      st.anchor = parent.lazy ? parent.anchor : l.parent;
      st.X_AL = (parent.lazy ? parent.X_AL : Eigen::Isometry3d::Identity()) * l.X_PJ;
      // Merge the mass into the anchor: combined CoM in the anchor's frame.
      if (l.mass > 0) {
        KinematicStep& a = steps_[static_cast<std::size_t>(st.anchor)];
        const Eigen::Vector3d c = st.X_AL * l.com_L;
        a.com_L = (a.mass * a.com_L + l.mass * c) / (a.mass + l.mass);
        a.mass += l.mass;
      }
      st.mass = 0;
    }
    steps_.push_back(st);
  }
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
  return a <= b && b < a + subtree_size_[static_cast<std::size_t>(a)];
}

std::vector<std::string> set_joint_values(const RobotModel& model, Eigen::VectorXd& q,
                                          const std::vector<std::string>& assignments) {
  std::vector<std::string> outside;
  for (const auto& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos)
      throw ModelError(fmt::format("'{}': expected NAME=VALUE (radians or metres)", a));
    const int j = model.joint_index(a.substr(0, eq));
    const std::string v = a.substr(eq + 1);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    // Beyond kMaxJointValue a revolute joint's sine is noise and a prismatic one's position
    // overflows the kinematics (1e308 gave a NaN pose with "stability index 1.0").
    if (v.empty() || *end != '\0' || !std::isfinite(x) || std::abs(x) > kMaxJointValue)
      throw ModelError(
          fmt::format("{}: '{}' is not a joint value (a number of at most {} rad or m)",
                      a.substr(0, eq), v, kMaxJointValue));
    const auto& lim = model.limits()[static_cast<std::size_t>(j)];
    if (x < lim.lower || x > lim.upper)
      outside.push_back(fmt::format("{} = {:g} is outside its limits [{:g}, {:g}]", a.substr(0, eq),
                                    x, lim.lower, lim.upper));
    q[j] = x;
  }
  return outside;
}

}  // namespace afford::robot
