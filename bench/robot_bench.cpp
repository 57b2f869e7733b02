// Whole-body kinematics speed of the bundled humanoid (31 DOF): afford's robot library vs Orocos
// KDL in the same run (docs/performance.md).
#include <benchmark/benchmark.h>

#include <random>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <afford/robot/collision.hpp>
#include <afford/robot/description.hpp>
#include <afford/robot/kinematics.hpp>
#include <afford/robot/leg_ik.hpp>

namespace {

using namespace afford::robot;

const std::string kUrdf = AFFORD_ROBOT_MODELS_DIR "/armar4_like/armar4_like.urdf";
constexpr int kConfigs = 1024;  // cycled, so that the branch predictor does not learn one posture

struct Fixture {
  RobotModel model = RobotModel::from_urdf_file(kUrdf);
  std::vector<Eigen::VectorXd> qs;
  KDL::Tree tree;
  KDL::Chain hand_chain;
  std::vector<std::vector<double>> kdl_qs;  // per config, per tree joint (KDL's q_nr order)
  std::vector<std::vector<double>> kdl_chain_qs;
  int hand = model.link_index("r_tcp");
  Fixture() {
    std::mt19937 rng(1);
    kdl_parser::treeFromFile(kUrdf, tree);
    tree.getChain("pelvis", "r_tcp", hand_chain);
    for (int c = 0; c < kConfigs; ++c) {
      Eigen::VectorXd q(model.dof());
      for (int i = 0; i < model.dof(); ++i) {
        const auto& l = model.limits()[static_cast<std::size_t>(i)];
        q[i] = std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
      }
      qs.push_back(q);
      std::vector<double> tq(tree.getNrOfJoints(), 0.0);
      for (const auto& [name, el] : tree.getSegments()) {
        const auto& seg = el.segment;
        if (seg.getJoint().getType() != KDL::Joint::None) {
          tq[el.q_nr] = q[model.joint_index(seg.getJoint().getName())];
        }
      }
      kdl_qs.push_back(tq);
      std::vector<double> cq;
      for (const auto& seg : hand_chain.segments) {
        if (seg.getJoint().getType() != KDL::Joint::None)
          cq.push_back(q[model.joint_index(seg.getJoint().getName())]);
      }
      kdl_chain_qs.push_back(cq);
    }
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_afford_FK_CoM(benchmark::State& st) {
  auto& f = fixture();
  RobotData d(f.model);
  int c = 0;
  for (auto _ : st) {
    forward_kinematics(f.model, d, f.qs[static_cast<std::size_t>(c++ & (kConfigs - 1))]);
    benchmark::DoNotOptimize(center_of_mass(f.model, d));
  }
}
BENCHMARK(BM_afford_FK_CoM);

void BM_afford_FK_CoM_HandJacobian(benchmark::State& st) {
  auto& f = fixture();
  RobotData d(f.model);
  Jacobian6 J(6, f.model.dof());
  int c = 0;
  for (auto _ : st) {
    forward_kinematics(f.model, d, f.qs[static_cast<std::size_t>(c++ & (kConfigs - 1))]);
    benchmark::DoNotOptimize(center_of_mass(f.model, d));
    frame_jacobian(f.model, d, f.hand, J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_afford_FK_CoM_HandJacobian);

void BM_afford_FK_CoM_CoMJacobian(benchmark::State& st) {
  auto& f = fixture();
  RobotData d(f.model);
  Jacobian3 J(3, f.model.dof());
  int c = 0;
  for (auto _ : st) {
    forward_kinematics(f.model, d, f.qs[static_cast<std::size_t>(c++ & (kConfigs - 1))]);
    com_jacobian(f.model, d, J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_afford_FK_CoM_CoMJacobian);

void BM_afford_FK_SelfCollision(benchmark::State& st) {
  static const Robot robot = Robot::load(AFFORD_ROBOT_MODELS_DIR "/armar4_like/armar4_like.yaml");
  static const SelfCollision sc(robot.model, robot.description);
  auto& f = fixture();
  RobotData d(robot.model);
  int c = 0, hits = 0;
  for (auto _ : st) {
    forward_kinematics(robot.model, d, f.qs[static_cast<std::size_t>(c++ & (kConfigs - 1))]);
    hits += sc.in_collision(robot.model, d);
  }
  st.counters["colliding_fraction"] = static_cast<double>(hits) / static_cast<double>(c);
}
BENCHMARK(BM_afford_FK_SelfCollision);

// Leg loop closure of double-support sampling: place the right sole 0.2 m right of the left one.
void BM_afford_LegClosure(benchmark::State& st) {
  static const Robot robot = Robot::load(AFFORD_ROBOT_MODELS_DIR "/armar4_like/armar4_like.yaml");
  static const LegIK ik(robot.model, robot.description, "right_foot", "left_foot");
  auto& f = fixture();
  RobotData d(robot.model);
  const Root root{robot.description.end_effector("left_foot").link, Eigen::Isometry3d::Identity()};
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = Eigen::Vector3d(0, -0.2, 0);
  int c = 0, closed = 0;
  for (auto _ : st) {
    Eigen::VectorXd q = f.qs[static_cast<std::size_t>(c++ & (kConfigs - 1))];
    closed += ik.solve(robot.model, d, q, root, target);
  }
  st.counters["closed_fraction"] = static_cast<double>(closed) / static_cast<double>(c);
}
BENCHMARK(BM_afford_LegClosure);

// KDL has no whole-tree CoM: the natural KDL code walks the tree with Segment::pose.
void kdl_tree_com(const KDL::SegmentMap::const_iterator& it, const KDL::Frame& X_BP,
                  const std::vector<double>& q, KDL::Vector& mc, double& m) {
  const auto& el = it->second;
  const double qi = el.segment.getJoint().getType() == KDL::Joint::None ? 0.0 : q[el.q_nr];
  const KDL::Frame X_BL = X_BP * el.segment.pose(qi);
  const auto& I = el.segment.getInertia();
  mc += I.getMass() * (X_BL * I.getCOG());
  m += I.getMass();
  for (const auto& child : el.children) kdl_tree_com(child, X_BL, q, mc, m);
}

void BM_KDL_TreeFK_CoM(benchmark::State& st) {
  auto& f = fixture();
  int c = 0;
  const auto root = f.tree.getRootSegment();
  for (auto _ : st) {
    KDL::Vector mc = KDL::Vector::Zero();
    double m = 0;
    kdl_tree_com(root, KDL::Frame::Identity(),
                 f.kdl_qs[static_cast<std::size_t>(c++ & (kConfigs - 1))], mc, m);
    benchmark::DoNotOptimize(mc);
  }
}
BENCHMARK(BM_KDL_TreeFK_CoM);

void BM_KDL_TreeFK_CoM_HandJacobian(benchmark::State& st) {
  auto& f = fixture();
  KDL::ChainJntToJacSolver jac(f.hand_chain);
  KDL::Jacobian J(f.hand_chain.getNrOfJoints());
  KDL::JntArray jq(f.hand_chain.getNrOfJoints());
  int c = 0;
  const auto root = f.tree.getRootSegment();
  for (auto _ : st) {
    const auto k = static_cast<std::size_t>(c++ & (kConfigs - 1));
    KDL::Vector mc = KDL::Vector::Zero();
    double m = 0;
    kdl_tree_com(root, KDL::Frame::Identity(), f.kdl_qs[k], mc, m);
    for (unsigned i = 0; i < jq.rows(); ++i) jq(i) = f.kdl_chain_qs[k][i];
    jac.JntToJac(jq, J);
    benchmark::DoNotOptimize(J.data.data());
  }
}
BENCHMARK(BM_KDL_TreeFK_CoM_HandJacobian);

void BM_KDL_HandChainFK(benchmark::State& st) {
  auto& f = fixture();
  KDL::ChainFkSolverPos_recursive fk(f.hand_chain);
  KDL::JntArray jq(f.hand_chain.getNrOfJoints());
  KDL::Frame X;
  int c = 0;
  for (auto _ : st) {
    const auto k = static_cast<std::size_t>(c++ & (kConfigs - 1));
    for (unsigned i = 0; i < jq.rows(); ++i) jq(i) = f.kdl_chain_qs[k][i];
    fk.JntToCart(jq, X);
    benchmark::DoNotOptimize(X.p);
  }
}
BENCHMARK(BM_KDL_HandChainFK);

}  // namespace

BENCHMARK_MAIN();
