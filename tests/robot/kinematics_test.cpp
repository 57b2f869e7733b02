// The robot library against independent references: Orocos KDL (FK, Jacobians), finite
// differences (Jacobians, COG Jacobian), a direct mass-weighted sum (CoM), hand-computed polygons
// (stability index) and the closed form of a planar 2-link arm (manipulability).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <afford/robot/collision.hpp>
#include <afford/robot/description.hpp>
#include <afford/robot/kinematics.hpp>
#include <afford/robot/leg_ik.hpp>
#include <afford/robot/manipulability.hpp>
#include <afford/robot/stability.hpp>

#include "test_support.hpp"

namespace {

using namespace afford::robot;

const std::string kModels = AFFORD_ROBOT_MODELS_DIR;
const std::string kDescriptions = AFFORD_TEST_DESCRIPTIONS_DIR;

std::string bundled_urdf() {
  return kModels + "/armar4_like/armar4_like.urdf";
}

struct RobotCase {
  std::string urdf;
  std::string description;
  std::vector<std::pair<std::string, std::string>> chains;  // (base, tip) for the KDL comparison
  // Third-party robots: the URDF in the real test data (urdf stays "" until available()).
  std::string test_data_file;
};

std::vector<RobotCase> cases() {
  return {
      {bundled_urdf(),
       kModels + "/armar4_like/armar4_like.yaml",
       {{"pelvis", "r_tcp"}, {"pelvis", "l_sole"}, {"pelvis", "head_camera"}, {"l_sole", "r_tcp"}},
       ""},
      {"",
       kDescriptions + "/jvrc1.yaml",
       {{"base_link", "r_wrist"}, {"base_link", "l_ankle"}, {"l_ankle", "r_wrist"}},
       "robots/jvrc1.urdf"},
      {"",
       kDescriptions + "/talos.yaml",
       {{"base_link", "gripper_left_base_link"},
        {"base_link", "right_sole_link"},
        {"left_sole_link", "gripper_right_base_link"}},
       "robots/talos_full_v2.urdf"},
      {"",
       kDescriptions + "/g1.yaml",
       {{"pelvis", "left_rubber_hand"},
        {"pelvis", "right_ankle_roll_link"},
        {"left_ankle_roll_link", "right_rubber_hand"}},
       "robots/g1_29dof_rev_1_0.urdf"},
  };
}

// The bundled robot always; a third-party one when the real test data has it: then its urdf is
// set (else the skip line is printed).
bool available(RobotCase& c) {
  if (c.test_data_file.empty()) return true;
  const auto path = afford::testing::test_data(c.test_data_file);
  if (path) c.urdf = *path;
  return path.has_value();
}

Eigen::VectorXd random_q(const RobotModel& m, std::mt19937& rng) {
  Eigen::VectorXd q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    const auto& l = m.limits()[static_cast<std::size_t>(i)];
    const double lo = std::isfinite(l.lower) ? l.lower : -M_PI;
    const double hi = std::isfinite(l.upper) ? l.upper : M_PI;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

Eigen::Isometry3d from_kdl(const KDL::Frame& f) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = f.M(r, c);
    X.translation()[r] = f.p[r];
  }
  return X;
}

// Joint values of a KDL chain from ours: KDL has no mimic joints, so a mimic gets its computed
// value.
KDL::JntArray kdl_q(const KDL::Chain& chain, const RobotModel& m, const Eigen::VectorXd& q,
                    std::vector<std::pair<int, double>>& column_of) {
  KDL::JntArray jq(chain.getNrOfJoints());
  column_of.clear();
  unsigned k = 0;
  for (const auto& seg : chain.segments) {
    if (seg.getJoint().getType() == KDL::Joint::None) continue;
    const std::string jn = seg.getJoint().getName();
    int link = -1;
    for (int i = 0; i < m.num_links(); ++i) {
      if (m.links()[static_cast<std::size_t>(i)].joint_name == jn) link = i;
    }
    EXPECT_GE(link, 0) << jn;
    const Link& l = m.links()[static_cast<std::size_t>(link)];
    jq(k++) = joint_value(l, q);
    column_of.emplace_back(l.q_index, l.is_mimic ? l.mimic_multiplier : 1.0);
  }
  return jq;
}

class AgainstKdl : public ::testing::TestWithParam<int> {};

TEST_P(AgainstKdl, ForwardKinematicsAndJacobians) {
  auto c = cases()[static_cast<std::size_t>(GetParam())];
  if (!available(c)) GTEST_SKIP() << "no test data";
  const RobotModel m = RobotModel::from_urdf_file(c.urdf);
  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromFile(c.urdf, tree));
  RobotData d(m);
  std::mt19937 rng(42);
  for (const auto& [base, tip] : c.chains) {
    KDL::Chain chain;
    ASSERT_TRUE(tree.getChain(base, tip, chain)) << base << " -> " << tip;
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::ChainJntToJacSolver jac(chain);
    const int b = m.link_index(base), t = m.link_index(tip);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = random_q(m, rng);
      forward_kinematics(m, d, q, Root{b, Eigen::Isometry3d::Identity()});
      std::vector<std::pair<int, double>> cols;
      const KDL::JntArray jq = kdl_q(chain, m, q, cols);
      KDL::Frame f;
      ASSERT_GE(fk.JntToCart(jq, f), 0);
      const Eigen::Isometry3d X_ref = from_kdl(f), X = frame_pose(m, d, t);
      EXPECT_LT((X.translation() - X_ref.translation()).norm(), 1e-9) << base << "->" << tip;
      EXPECT_LT((X.linear() - X_ref.linear()).norm(), 1e-9) << base << "->" << tip;
      KDL::Jacobian Jk(chain.getNrOfJoints());
      ASSERT_GE(jac.JntToJac(jq, Jk), 0);
      Eigen::MatrixXd Jref = Eigen::MatrixXd::Zero(6, m.dof());
      for (std::size_t k = 0; k < cols.size(); ++k) {
        for (int r = 0; r < 6; ++r)
          Jref(r, cols[k].first) +=
              cols[k].second * Jk(static_cast<unsigned>(r), static_cast<unsigned>(k));
      }
      Jacobian6 J;
      frame_jacobian(m, d, t, J);
      EXPECT_LT((J - Jref).norm(), 1e-9) << base << "->" << tip << "\n" << J << "\n\n" << Jref;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, AgainstKdl, ::testing::Range(0, 4));

// Orientation difference as a rotation vector (small angles).
Eigen::Vector3d rot_diff(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::AngleAxisd aa(a * b.transpose());
  return aa.angle() * aa.axis();
}

class FiniteDifferences : public ::testing::TestWithParam<int> {};

TEST_P(FiniteDifferences, FrameAndComJacobiansWithAFootFixed) {
  auto c = cases()[static_cast<std::size_t>(GetParam())];
  if (!available(c)) GTEST_SKIP() << "no test data";
  const Robot robot = Robot::load(c.urdf, c.description);
  const RobotModel& m = robot.model;
  const auto& foot = robot.description.end_effector("left_foot");
  const auto& hand = robot.description.end_effector("right_hand");
  RobotData d(m), d2(m);
  std::mt19937 rng(7);
  Root root{foot.link, Eigen::Isometry3d::Identity()};
  root.X_WR.translation() = Eigen::Vector3d(0.3, -0.2, 0.1);
  root.X_WR.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double h = 1e-6;
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = random_q(m, rng);
    forward_kinematics(m, d, q, root);
    Jacobian6 J;
    const Eigen::Vector3d p_LP(0.01, -0.02, 0.03);
    frame_jacobian(m, d, hand.link, J, p_LP);
    Jacobian3 Jc;
    com_jacobian(m, d, Jc);
    // The root stays where it was put.
    EXPECT_LT((frame_pose(m, d, foot.link).matrix() - root.X_WR.matrix()).norm(), 1e-12);
    for (int i = 0; i < m.dof(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      forward_kinematics(m, d2, qp, root);
      const Eigen::Isometry3d Xp = frame_pose(m, d2, hand.link);
      const Eigen::Vector3d cp = center_of_mass(m, d2);
      forward_kinematics(m, d2, qm, root);
      const Eigen::Isometry3d Xm = frame_pose(m, d2, hand.link);
      const Eigen::Vector3d cm = center_of_mass(m, d2);
      const Eigen::Vector3d v = (Xp * p_LP - Xm * p_LP) / (2 * h);
      const Eigen::Vector3d w = rot_diff(Xp.linear(), Xm.linear()) / (2 * h);
      EXPECT_LT((J.col(i).head<3>() - v).norm(), 1e-6)
          << m.joint_names()[static_cast<std::size_t>(i)];
      EXPECT_LT((J.col(i).tail<3>() - w).norm(), 1e-6)
          << m.joint_names()[static_cast<std::size_t>(i)];
      EXPECT_LT((Jc.col(i) - (cp - cm) / (2 * h)).norm(), 1e-6)
          << m.joint_names()[static_cast<std::size_t>(i)];
    }
  }
}

TEST_P(FiniteDifferences, CenterOfMassIsTheMassWeightedSumOfLinkComs) {
  auto c = cases()[static_cast<std::size_t>(GetParam())];
  if (!available(c)) GTEST_SKIP() << "no test data";
  const RobotModel m = RobotModel::from_urdf_file(c.urdf);
  RobotData d(m);
  std::mt19937 rng(3);
  const Eigen::VectorXd q = random_q(m, rng);
  forward_kinematics(m, d, q, Root{m.num_links() - 1, Eigen::Isometry3d::Identity()});
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0;
  for (int i = 0; i < m.num_links(); ++i) {
    const Link& l = m.links()[static_cast<std::size_t>(i)];
    sum += l.mass * (frame_pose(m, d, i) * l.com_L);
    mass += l.mass;
  }
  EXPECT_NEAR(mass, m.total_mass(), 1e-9);
  EXPECT_LT((center_of_mass(m, d) - sum / mass).norm(), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Robots, FiniteDifferences, ::testing::Range(0, 4));

TEST(RobotModels, ThirdPartyHumanoidsLoadWithTheirDescriptions) {
  struct Expect {
    int c;
    double mass;
    int dof;
  };
  // Masses and independent joints as tests/data/README.md states them; kdl_parser drops the root
  // link's inertia, we keep it.
  for (const auto& e : {Expect{1, 62.40, 34}, Expect{2, 93.34, 32}, Expect{3, 33.34, 29}}) {
    auto c = cases()[static_cast<std::size_t>(e.c)];
    if (!available(c)) GTEST_SKIP() << "no test data";
    const Robot r = Robot::load(c.urdf, c.description);
    EXPECT_NEAR(r.model.total_mass(), e.mass, 0.01) << c.urdf;
    EXPECT_EQ(r.model.dof(), e.dof) << c.urdf;
    EXPECT_EQ(r.description.end_effectors.size(), 4u);
  }
}

TEST(RobotModels, BundledHumanoid) {
  const Robot r = Robot::load(kModels + "/armar4_like/armar4_like.yaml");
  EXPECT_EQ(r.model.dof(), 31);
  EXPECT_NEAR(r.model.total_mass(), 70.4, 0.5);
  RobotData d(r.model);
  const auto& lf = r.description.end_effector("left_foot");
  forward_kinematics(r.model, d, Eigen::VectorXd::Zero(r.model.dof()),
                     Root{lf.link, Eigen::Isometry3d::Identity()});
  // Standing straight: the head's top is about 1.75 m above the sole; both soles on z = 0.
  const auto& rf = r.description.end_effector("right_foot");
  EXPECT_NEAR(frame_pose(r.model, d, rf.link).translation().z(), 0.0, 1e-12);
  EXPECT_NEAR(frame_pose(r.model, d, rf.link).translation().y(), -0.2, 1e-12);
  const double head_top =
      (frame_pose(r.model, d, r.model.link_index("head")) * Eigen::Vector3d(0, 0, 0.2)).z();
  EXPECT_NEAR(head_top, 1.73, 0.05);
  // The TCP axes follow Fig. 7: at q = 0 the left palm faces the body (-y), so z_eef = +y, and the
  // fingers (x_eef) point down.
  const Eigen::Matrix3d R =
      frame_pose(r.model, d, r.description.end_effector("left_hand").link).linear();
  EXPECT_LT((R.col(2) - Eigen::Vector3d::UnitY()).norm(), 1e-9);
  EXPECT_LT((R.col(0) + Eigen::Vector3d::UnitZ()).norm(), 1e-9);
}

TEST(Kinematics, FastSinCosMatchesLibm) {
  std::mt19937 rng(11);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = std::uniform_real_distribution<double>(-100, 100)(rng);
    double s, c;
    detail::fast_sincos(x, s, c);
    worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
  }
  for (double x : {0.0, M_PI / 4, M_PI / 2, -M_PI / 2, M_PI, 3 * M_PI / 4, 1e-300}) {
    double s, c;
    detail::fast_sincos(x, s, c);
    worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
  }
  EXPECT_LT(worst, 4e-16);
}

TEST(Stability, HandComputedPolygons) {
  // Unit square: centroid (0.5, 0.5) at depth 0.5.
  const auto sq = support_polygon({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0}});
  ASSERT_EQ(sq.vertices.size(), 4u);
  EXPECT_NEAR(sq.area, 1.0, 1e-12);
  EXPECT_NEAR(sq.centroid_depth, 0.5, 1e-12);
  EXPECT_NEAR(stability_index(sq, {0.5, 0.5}), 1.0, 1e-12);
  EXPECT_NEAR(stability_index(sq, {0.25, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(stability_index(sq, {0.9, 0.95}), 0.1, 1e-12);
  EXPECT_EQ(stability_index(sq, {1.2, 0.5}), 0.0);
  EXPECT_EQ(stability_index(sq, {1.0, 0.5}), 0.0);  // on the border
  // Right triangle (0,0), (4,0), (0,3): centroid (4/3, 1); its distance to the hypotenuse
  // 3x + 4y = 12 is |4 + 4 - 12| / 5 = 0.8, to the legs 1 and 4/3: depth 0.8.
  const auto tri = support_polygon({{0, 0, 0}, {4, 0, 0}, {0, 3, 0}});
  EXPECT_NEAR(tri.centroid.x(), 4.0 / 3, 1e-12);
  EXPECT_NEAR(tri.centroid.y(), 1.0, 1e-12);
  EXPECT_NEAR(tri.centroid_depth, 0.8, 1e-12);
  EXPECT_NEAR(stability_index(tri, {0.4, 0.4}), 0.4 / 0.8, 1e-12);
  // Degenerate (two feet points on a line) and shrinking.
  EXPECT_EQ(stability_index(support_polygon({{0, 0, 0}, {1, 0, 0}}), {0.5, 0}), 0.0);
  const auto small = shrink(sq, 0.1);
  EXPECT_NEAR(small.area, 0.64, 1e-9);
  EXPECT_TRUE(shrink(sq, 0.6).vertices.empty());
}

TEST(Manipulability, PlanarTwoLinkArmClosedForm) {
  const double l1 = 0.7, l2 = 0.4;
  const std::string urdf = R"(<robot name="planar">
    <link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
    <link name="upper"/><link name="lower"/><link name="tip"/>
    <joint name="q1" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
      <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
    <joint name="q2" type="revolute"><parent link="upper"/><child link="lower"/><origin xyz="0.7 0 0"/>
      <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
    <joint name="tip_joint" type="fixed"><parent link="lower"/><child link="tip"/><origin xyz="0.4 0 0"/></joint>
  </robot>)";
  const RobotModel m = RobotModel::from_urdf_string(urdf, "planar");
  RobotData d(m);
  for (double q2 : {0.0, 0.3, 1.2, M_PI / 2, -2.0}) {
    forward_kinematics(m, d, Eigen::Vector2d(0.5, q2));
    Jacobian6 J;
    frame_jacobian(m, d, m.link_index("tip"), J);
    const Eigen::MatrixXd Jxy = J.topRows<2>();
    EXPECT_NEAR(yoshikawa(Jxy), l1 * l2 * std::abs(std::sin(q2)), 1e-12) << q2;
  }
  // Ref. 19's extended measure, by hand at q = (0, pi/2): J = [[-0.4, -0.4], [0.7, 0]]. Joint 2
  // is 1.43 rad from its upper limit (3) and 4.57 from its lower one: Tsai's gradient
  // 36 (a - b) / (4 a^2 b^2) = 0.6626, so moving it up is penalised by 1 / sqrt(1.6626) = 0.7756,
  // moving it down not at all (joint 1 is mid-range: no penalty).
  const Eigen::Vector2d q(0.0, M_PI / 2);
  forward_kinematics(m, d, q);
  Jacobian6 J;
  frame_jacobian(m, d, m.link_index("tip"), J);
  const Eigen::MatrixXd Jxy = J.topRows<2>();
  const double a = M_PI / 2 + 3, b = 3 - M_PI / 2;
  const double w = 1 / std::sqrt(1 + 36 * (a - b) / (4 * a * a * b * b));
  const auto p = joint_limit_penalties(m.limits(), q, {0, 1});
  EXPECT_NEAR(p.up[1], w, 1e-12);
  EXPECT_EQ(p.down[1], 1.0);
  EXPECT_EQ(p.up[0], 1.0);
  EXPECT_EQ(p.down[0], 1.0);
  // Column 2 is (-0.4, 0): a task motion toward -x moves joint 2 up (penalised), toward +x down.
  // Two of the four quadrants differ, the worst one is the measure: isotropy of 2 x 2 matrices in
  // closed form (singular values from the trace and determinant of M M^T).
  const auto iso = [](double m00, double m01, double m10, double m11) {
    const double p00 = m00 * m00 + m01 * m01, p11 = m10 * m10 + m11 * m11,
                 p01 = m00 * m10 + m01 * m11;
    const double tr = p00 + p11, det = p00 * p11 - p01 * p01;
    const double r = std::sqrt(tr * tr / 4 - det);
    return std::sqrt((tr / 2 - r) / (tr / 2 + r));
  };
  const double expected = std::min(iso(-0.4, -0.4, 0.7, 0), iso(-0.4, -0.4 * w, 0.7, 0));
  EXPECT_NEAR(expected, 0.32098, 1e-4);  // the worked numbers above
  EXPECT_NEAR(extended_manipulability(Jxy, p), expected, 1e-9);
  // Mirrored (q2 = -pi/2): the same value, the other quadrant penalised.
  forward_kinematics(m, d, Eigen::Vector2d(0.0, -M_PI / 2));
  frame_jacobian(m, d, m.link_index("tip"), J);
  EXPECT_NEAR(extended_manipulability(
                  J.topRows<2>(),
                  joint_limit_penalties(m.limits(), Eigen::Vector2d(0.0, -M_PI / 2), {0, 1})),
              expected, 1e-9);
  // The self-distance penalty 1 - exp(-30 d): 5 cm from the body costs 22 %.
  EXPECT_NEAR(extended_manipulability(Jxy, p, 0.05), expected * (1 - std::exp(-1.5)), 1e-9);
  // At a limit: nothing toward it.
  const auto at = joint_limit_penalties(m.limits(), Eigen::Vector2d(3.0, 0), {0});
  EXPECT_EQ(at.up[0], 0.0);
  EXPECT_EQ(at.down[0], 1.0);
  // Rotation against translation: a 6 x 6 identity twist Jacobian has isotropy 1, with the
  // rotational rows scaled by 0.1 m/rad it is 0.1; no penalty anywhere.
  const LimitPenalties none{Eigen::VectorXd::Ones(6), Eigen::VectorXd::Ones(6)};
  EXPECT_NEAR(extended_manipulability(Eigen::MatrixXd::Identity(6, 6), none), kRotationScaleM,
              1e-12);
  EXPECT_NEAR(extended_manipulability(Eigen::MatrixXd::Identity(6, 6), none,
                                      std::numeric_limits<double>::infinity(),
                                      ManipulabilityParams{.rotation_scale_m = 1.0}),
              1.0, 1e-12);
}

PlacedShape box(Eigen::Vector3d p, Eigen::Vector3d size, double yaw = 0) {
  return {CollisionShape::Kind::box,
          Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(), p, size};
}
PlacedShape capsule(Eigen::Vector3d p, double r, double len,
                    const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  return {CollisionShape::Kind::capsule, R, p, {r, len, 0}};
}
PlacedShape sphere(Eigen::Vector3d p, double r) {
  return {CollisionShape::Kind::sphere, Eigen::Matrix3d::Identity(), p, {r, 0, 0}};
}

TEST(Collision, ConvexPairsAgainstClosedForms) {
  // Spheres: intersect iff the centre distance is below the sum of radii.
  EXPECT_TRUE(intersect(sphere({0, 0, 0}, 1), sphere({1.99, 0, 0}, 1)));
  EXPECT_FALSE(intersect(sphere({0, 0, 0}, 1), sphere({2.01, 0, 0}, 1)));
  // Unit boxes, axis-aligned and rotated by 45 degrees (its corner reaches sqrt(2)/2).
  EXPECT_TRUE(intersect(box({0, 0, 0}, {1, 1, 1}), box({0.99, 0, 0}, {1, 1, 1})));
  EXPECT_FALSE(intersect(box({0, 0, 0}, {1, 1, 1}), box({1.01, 0, 0}, {1, 1, 1})));
  EXPECT_TRUE(intersect(box({0, 0, 0}, {1, 1, 1}), box({0.5 + 0.7, 0, 0}, {1, 1, 1}, M_PI / 4)));
  EXPECT_FALSE(intersect(box({0, 0, 0}, {1, 1, 1}), box({0.5 + 0.72, 0, 0}, {1, 1, 1}, M_PI / 4)));
  // Capsules: parallel, 0.2 m radius each, segments 1 m apart along x -> touching at 0.4 apart.
  EXPECT_TRUE(intersect(capsule({0, 0, 0}, 0.2, 1), capsule({0.39, 0, 0}, 0.2, 1)));
  EXPECT_FALSE(intersect(capsule({0, 0, 0}, 0.2, 1), capsule({0.41, 0, 0}, 0.2, 1)));
  // Crossed capsules: one along z, one along x, 0.3 above the first one's top end cap.
  const Eigen::Matrix3d along_x =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_TRUE(intersect(capsule({0, 0, 0}, 0.1, 1), capsule({0, 0, 0.5 + 0.19}, 0.1, 2, along_x)));
  EXPECT_FALSE(intersect(capsule({0, 0, 0}, 0.1, 1), capsule({0, 0, 0.5 + 0.21}, 0.1, 2, along_x)));
  // Sphere against a box face and a box corner.
  EXPECT_TRUE(intersect(box({0, 0, 0}, {1, 1, 1}), sphere({0.5 + 0.29, 0, 0}, 0.3)));
  EXPECT_FALSE(intersect(box({0, 0, 0}, {1, 1, 1}), sphere({0.5 + 0.31, 0, 0}, 0.3)));
  const double corner = 0.5 + 0.3 / std::sqrt(3.0);
  EXPECT_TRUE(intersect(box({0, 0, 0}, {1, 1, 1}),
                        sphere({corner - 0.01, corner - 0.01, corner - 0.01}, 0.3)));
  EXPECT_FALSE(intersect(box({0, 0, 0}, {1, 1, 1}),
                         sphere({corner + 0.01, corner + 0.01, corner + 0.01}, 0.3)));
  // Containment.
  EXPECT_TRUE(intersect(box({0, 0, 0}, {2, 2, 2}), sphere({0.1, 0.2, 0.3}, 0.1)));
}

TEST(Collision, PenetrationDepthAgainstClosedForms) {
  // Unit boxes overlapping by 3 cm along x.
  EXPECT_NEAR(penetration_depth(box({0, 0, 0}, {1, 1, 1}), box({0.97, 0, 0}, {1, 1, 1})), 0.03,
              2e-4);
  // A sphere 5 cm into a box face (its deepest point at x = 0.45).
  EXPECT_NEAR(penetration_depth(sphere({0.75, 0, 0}, 0.3), box({0, 0, 0}, {1, 1, 1})), 0.05, 2e-4);
  // A 3 cm thick palm whose face is 5 mm inside a 2 cm rail (a capsule along z).
  EXPECT_NEAR(penetration_depth(box({0.03, 0, 0}, {0.03, 0.09, 0.18}), capsule({0, 0, 0}, 0.02, 1)),
              0.005, 2e-4);
  // Apart, and just touching (the palm's face on the rail's surface): nothing.
  EXPECT_EQ(penetration_depth(box({0.04, 0, 0}, {0.03, 0.09, 0.18}), capsule({0, 0, 0}, 0.02, 1)),
            0.0);
  EXPECT_LT(penetration_depth(box({0.035, 0, 0}, {0.03, 0.09, 0.18}), capsule({0, 0, 0}, 0.02, 1)),
            2e-4);
  // b inside a: as deep as b allows (its radius).
  EXPECT_NEAR(penetration_depth(box({0, 0, 0}, {2, 2, 2}), sphere({0.1, 0, 0}, 0.1)), 0.1, 2e-4);
}

TEST(Collision, DistanceAgainstClosedForms) {
  EXPECT_NEAR(distance(sphere({0, 0, 0}, 1), sphere({2.5, 0, 0}, 1)), 0.5, 2e-4);
  EXPECT_NEAR(distance(box({0, 0, 0}, {1, 1, 1}), box({1.3, 0, 0}, {1, 1, 1})), 0.3, 2e-4);
  // A capsule above a box's corner: to the corner, along the diagonal of x and y.
  EXPECT_NEAR(distance(box({0, 0, 0}, {1, 1, 1}), capsule({0.7, 0.7, 0}, 0.1, 4)),
              std::sqrt(2 * 0.2 * 0.2) - 0.1, 2e-4);
  EXPECT_EQ(distance(box({0, 0, 0}, {1, 1, 1}), box({0.9, 0, 0}, {1, 1, 1})), 0.0);
  EXPECT_TRUE(intersect(sphere({0, 0, 0}, 1), sphere({2.5, 0, 0}, 1), 0.51));
  EXPECT_FALSE(intersect(sphere({0, 0, 0}, 1), sphere({2.5, 0, 0}, 1), 0.49));
}

TEST(Collision, BundledRobotRestIsFreeAndAHandInTheChestIsNot) {
  const Robot r = Robot::load(kModels + "/armar4_like/armar4_like.yaml");
  const SelfCollision sc(r.model, r.description);
  EXPECT_GT(sc.checked_pairs().size(), 50u);
  RobotData d(r.model);
  forward_kinematics(r.model, d, r.description.rest_posture);
  std::pair<int, int> hit{-1, -1};
  EXPECT_FALSE(sc.in_collision(r.model, d, &hit))
      << r.model.links()[static_cast<std::size_t>(std::max(hit.first, 0))].name << " / "
      << r.model.links()[static_cast<std::size_t>(std::max(hit.second, 0))].name;
  forward_kinematics(r.model, d, Eigen::VectorXd::Zero(r.model.dof()));
  EXPECT_FALSE(sc.in_collision(r.model, d));
  // Right arm swung across the body: upper arm forward and inward, forearm bent into the chest.
  Eigen::VectorXd q = r.description.rest_posture;
  q[r.model.joint_index("r_shoulder_pitch")] = -0.6;
  q[r.model.joint_index("r_shoulder_roll")] = 0.2;
  q[r.model.joint_index("r_shoulder_yaw")] = 1.2;
  q[r.model.joint_index("r_elbow")] = -2.2;
  forward_kinematics(r.model, d, q);
  EXPECT_TRUE(sc.in_collision(r.model, d, &hit));
  // Ref. 19's self-distance of the right arm (from the shoulder down) to the rest of the body: 0
  // in the chest; at rest, the arm 20 degrees out hangs beside the torso and thigh.
  const auto arm = limb_of(r.model, r.description.end_effector("right_hand").link);
  EXPECT_EQ(r.model.links()[static_cast<std::size_t>(arm.front())].name, "r_shoulder_pitch_link");
  EXPECT_EQ(sc.limb_distance(r.model, d, arm, 0.23), 0.0);
  forward_kinematics(r.model, d, r.description.rest_posture);
  const double rest = sc.limb_distance(r.model, d, arm, 0.23);
  EXPECT_GT(rest, 0.005);
  EXPECT_LT(rest, 0.23);
  // Knees crossed: the legs collide with each other.
  q = r.description.rest_posture;
  q[r.model.joint_index("l_hip_roll")] = -0.4;
  q[r.model.joint_index("r_hip_roll")] = 0.4;
  forward_kinematics(r.model, d, q);
  EXPECT_TRUE(sc.in_collision(r.model, d, &hit));
}

class LegClosure : public ::testing::TestWithParam<int> {};

// Targets made by FK of known leg configurations are reached, by the closed form on the bundled
// robot and numerically on the others; a target out of reach is refused and q left as it was.
TEST_P(LegClosure, PlacesTheSwingFootAtFkTargets) {
  auto c = cases()[static_cast<std::size_t>(GetParam())];
  if (!available(c)) GTEST_SKIP() << "no test data";
  const Robot r = Robot::load(c.urdf, c.description);
  const auto& m = r.model;
  const LegIK ik(m, r.description, "right_foot", "left_foot");
  // Closed form where the leg has its structure (the bundled robot, TALOS), numeric otherwise.
  EXPECT_EQ(ik.closed_form(), GetParam() == 0 || GetParam() == 2);
  const Root root{r.description.end_effector("left_foot").link, Eigen::Isometry3d::Identity()};
  const auto& rf = r.description.end_effector("right_foot");
  RobotData d(m);
  std::mt19937 rng(5);
  int solved = 0, trials = 40;
  for (int t = 0; t < trials; ++t) {
    Eigen::VectorXd q_true = r.description.rest_posture;
    for (int j : ik.joints()) {
      const auto& lim = m.limits()[static_cast<std::size_t>(j)];
      // The closed form handles the whole range; the numeric fallback starts from the rest posture,
      // so its targets stay within +-0.4 rad of it.
      const double lo = GetParam() == 0 ? lim.lower : std::max(lim.lower, q_true[j] - 0.4);
      const double hi = GetParam() == 0 ? lim.upper : std::min(lim.upper, q_true[j] + 0.4);
      q_true[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    if (GetParam() == 0)
      q_true[m.joint_index("r_knee")] = std::max(q_true[m.joint_index("r_knee")], 0.05);
    forward_kinematics(m, d, q_true, root);
    const Eigen::Isometry3d target = frame_pose(m, d, rf.link) * rf.X_LE;
    Eigen::VectorXd q = r.description.rest_posture;
    if (!ik.solve(m, d, q, root, target)) {
      ADD_FAILURE_AT(__FILE__, __LINE__) << "unsolved: " << q_true.transpose();
      continue;
    }
    ++solved;
    forward_kinematics(m, d, q, root);
    const Eigen::Isometry3d X = frame_pose(m, d, rf.link) * rf.X_LE;
    EXPECT_LT((X.translation() - target.translation()).norm(), 1e-6);
    EXPECT_LT(Eigen::AngleAxisd(X.linear() * target.linear().transpose()).angle(), 1e-5);
    for (int j = 0; j < m.dof(); ++j) {
      if (std::find(ik.joints().begin(), ik.joints().end(), j) == ik.joints().end()) {
        EXPECT_EQ(q[j], r.description.rest_posture[j]);  // only the leg moved
      }
    }
  }
  EXPECT_EQ(solved, trials) << c.urdf;
  // Out of reach: 2 m to the side.
  Eigen::VectorXd q = r.description.rest_posture;
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(0, -2.0, 0);
  EXPECT_FALSE(ik.solve(m, d, q, root, far));
  EXPECT_EQ(q, r.description.rest_posture);
}

INSTANTIATE_TEST_SUITE_P(Robots, LegClosure, ::testing::Range(0, 4));

TEST(LegClosure, StanceOfTheBundledRobot) {
  // Double support: right sole 0.2 m to the right of the left one, both flat (the stance of the
  // reachability maps), with the pelvis lowered by a bent left leg.
  const Robot r = Robot::load(kModels + "/armar4_like/armar4_like.yaml");
  const LegIK ik(r.model, r.description, "right_foot", "left_foot");
  const Root root{r.description.end_effector("left_foot").link, Eigen::Isometry3d::Identity()};
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = Eigen::Vector3d(0, -0.2, 0);
  RobotData d(r.model);
  Eigen::VectorXd q = r.description.rest_posture;
  ASSERT_TRUE(ik.solve(r.model, d, q, root, target));
  // Symmetric legs: the right knee bends like the left one.
  EXPECT_NEAR(q[r.model.joint_index("r_knee")], q[r.model.joint_index("l_knee")], 1e-9);
}

// ---- bad input ----

std::string write(const std::string& name, const std::string& text) {
  return afford::testing::write_temp_file(text, "-" + name);
}

template <class F>
void expect_model_error(F f, std::initializer_list<std::string> parts) {
  afford::testing::expect_throw_with<ModelError>(f, parts);
}

TEST(BadInput, UrdfErrorsNameFileAndElement) {
  const auto broken = write("broken.urdf", "<robot name='x'><link name='a'></robot>");
  expect_model_error([&] { RobotModel::from_urdf_file(broken); }, {broken, "not a valid URDF"});
  const auto massless =
      write("massless.urdf",
            "<robot name='x'><link name='a'/><link name='b'/><joint name='j' type='revolute'>"
            "<parent link='a'/><child link='b'/><axis xyz='0 0 1'/>"
            "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>");
  expect_model_error([&] { RobotModel::from_urdf_file(massless); }, {massless, "<inertial>"});
  const auto nomass = write("nomass.urdf",
                            "<robot name='x'><link name='a'><inertial><origin xyz='0 0 0'/>"
                            "<inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/>"
                            "</inertial></link></robot>");
  expect_model_error([&] { RobotModel::from_urdf_file(nomass); }, {nomass});
  const auto nolimit = write(
      "nolimit.urdf",
      "<robot name='x'><link name='a'><inertial><mass value='1'/><inertia ixx='1' ixy='0'"
      " ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link><link name='b'/><joint name='j'"
      " type='prismatic'><parent link='a'/><child link='b'/><axis xyz='0 0 1'/></joint></robot>");
  expect_model_error([&] { RobotModel::from_urdf_file(nolimit); }, {nolimit});
  expect_model_error([&] { RobotModel::from_urdf_file("/nonexistent.urdf"); },
                     {"/nonexistent.urdf"});
}

TEST(BadInput, DescriptionErrorsNameFileLineAndElement) {
  const std::string urdf = bundled_urdf();
  const auto unknown_link = write(
      "d1.yaml", "robot: armar4_like\nend_effectors:\n  left_hand: {kind: hand, link: l_palm}\n");
  expect_model_error([&] { Robot::load(urdf, unknown_link); },
                     {unknown_link + ":3", "no link 'l_palm'", "armar4_like"});
  const auto unknown_key = write("d2.yaml", "robot: armar4_like\nend_effector: {}\n");
  expect_model_error([&] { Robot::load(urdf, unknown_key); },
                     {unknown_key + ":2", "unknown key 'end_effector'"});
  const auto wrong_robot = write("d3.yaml", "robot: talos\n");
  expect_model_error([&] { Robot::load(urdf, wrong_robot); },
                     {"for robot 'talos'", "'armar4_like'"});
  const auto bad_rest = write("d4.yaml", "robot: armar4_like\nrest_posture:\n  l_knee: -1.0\n");
  expect_model_error([&] { Robot::load(urdf, bad_rest); },
                     {bad_rest + ":3", "outside the joint's limits"});
  const auto bad_joint =
      write("d5.yaml", "robot: armar4_like\ngroups:\n  arm: [l_elbow, l_wrist]\n");
  expect_model_error([&] { Robot::load(urdf, bad_joint); },
                     {bad_joint + ":3", "no independent joint 'l_wrist'"});
  const auto few_contacts = write(
      "d6.yaml",
      "robot: armar4_like\nend_effectors:\n  f: {kind: foot, link: l_sole, contacts: [[0,0,0]]}\n");
  expect_model_error([&] { Robot::load(urdf, few_contacts); }, {few_contacts, "at least 3"});
  const Robot r = Robot::load(kModels + "/armar4_like/armar4_like.yaml");
  expect_model_error([&] { r.description.end_effector("tail"); },
                     {"no end effector 'tail'", "left_hand"});
  expect_model_error([&] { r.model.link_index("wing"); }, {"no link or frame 'wing'"});
  RobotData d(r.model);
  EXPECT_THROW(forward_kinematics(r.model, d, Eigen::VectorXd::Zero(3)), std::invalid_argument);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(r.model.dof());
  q[4] = std::nan("");
  EXPECT_THROW(forward_kinematics(r.model, d, q), std::invalid_argument);
}

}  // namespace
