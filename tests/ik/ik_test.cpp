// Whole-body IK: targets made from FK of random valid, stable configurations (feasible by
// construction) are solved, and every constraint of the result is checked here with FK; TSRs with a
// free rotation are respected; an unreachable target comes back infeasible within its budget.
#include <chrono>
#include <cmath>
#include <ctime>
#include <tuple>

#include <gtest/gtest.h>

#include <afford/ik/ik.hpp>
#include <afford/ik/scene.hpp>
#include <afford/reachability/generator.hpp>
#include <afford/robot/collision.hpp>
#include <afford/robot/kinematics.hpp>
#include <afford/robot/stability.hpp>

#include "test_support.hpp"

namespace {

namespace ik = afford::ik;
namespace rb = afford::robot;

const std::string kRobot = std::string(AFFORD_ROBOT_MODELS_DIR) + "/armar4_like/armar4_like.yaml";

class WholeBodyIkTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { robot_ = std::make_unique<rb::Robot>(rb::Robot::load(kRobot)); }
  static void TearDownTestSuite() { robot_.reset(); }

  // Independent checks of q with FK: limits, the right foot on its stance pose, the CoM inside the
  // feet's polygon by the margin, no self-collision; returns the TCP pose of eef.
  static Eigen::Isometry3d check(const ik::WholeBodyIk& solver, const Eigen::VectorXd& q,
                                 const std::string& eef, double margin) {
    const auto& m = robot_->model;
    for (int j = 0; j < m.dof(); ++j) {
      EXPECT_GE(q[j], m.limits()[j].lower - 1e-9) << "joint " << j;
      EXPECT_LE(q[j], m.limits()[j].upper + 1e-9) << "joint " << j;
    }
    const auto& lf = robot_->description.end_effector("left_foot");
    const auto& rf = robot_->description.end_effector("right_foot");
    rb::RobotData d(m);
    rb::forward_kinematics(m, d, q, rb::Root{lf.link, solver.X_S_left_sole() * lf.X_LE.inverse()});
    const Eigen::Isometry3d X_R = rb::frame_pose(m, d, rf.link) * rf.X_LE;
    EXPECT_LT((X_R.translation() - solver.X_S_right_sole().translation()).norm(), 1e-3)
        << "right foot position";
    EXPECT_LT(Eigen::AngleAxisd(X_R.linear()).angle(), 1e-2) << "right foot flat";
    std::vector<Eigen::Vector3d> contacts;
    for (const auto& c : lf.contacts_E) contacts.push_back(solver.X_S_left_sole() * c);
    for (const auto& c : rf.contacts_E) contacts.push_back(solver.X_S_right_sole() * c);
    const Eigen::Vector3d com = rb::center_of_mass(m, d);
    EXPECT_GE(rb::signed_distance(rb::support_polygon(contacts), com.head<2>()), margin - 1e-4)
        << "static stability";
    EXPECT_FALSE(rb::SelfCollision(m, robot_->description).in_collision(m, d)) << "self-collision";
    const auto& e = robot_->description.end_effector(eef);
    return rb::frame_pose(m, d, e.link) * e.X_LE;
  }

  static std::unique_ptr<rb::Robot> robot_;
};
std::unique_ptr<rb::Robot> WholeBodyIkTest::robot_;

TEST_F(WholeBodyIkTest, SolvesTargetsFromFkOfRandomStableConfigurations) {
  afford::reachability::GenerationOptions o;  // right hand, double support: the IK's stance
  const afford::reachability::Generator gen(*robot_, o);
  const ik::WholeBodyIk solver(*robot_);
  int tried = 0, solved = 0;
  for (uint64_t i = 0; tried < 10 && i < 200000; ++i) {
    const auto s = gen.sample(i);
    if (!s.valid || s.quality < 0.3) continue;  // stable with a margin: feasible by construction
    ++tried;
    ik::Request req;  // its budget stretched by an instrumented build (ik::effective_budget_s)
    ik::Target t;
    t.end_effector = "right_hand";
    t.name = "target";
    t.tsr.X_SW = s.X_SE;  // all bounds 0: exactly this pose
    req.targets.push_back(t);
    req.stability_margin_m = 0.01;
    const auto r = solver.solve(req);
    EXPECT_EQ(r.status, ik::Result::Status::solved) << "sample " << i << ", " << r.solver_status;
    if (r.status != ik::Result::Status::solved) continue;
    ++solved;
    const Eigen::Isometry3d X_SE = check(solver, r.q, "right_hand", req.stability_margin_m);
    EXPECT_LT((X_SE.translation() - s.X_SE.translation()).norm(), 1e-3);
    EXPECT_LT(Eigen::AngleAxisd(X_SE.linear().transpose() * s.X_SE.linear()).angle(), 1e-2);
    EXPECT_GT(r.stability_index, 0.0);
    for (const auto& res : r.residuals)
      EXPECT_TRUE(res.satisfied()) << res.name << " " << res.value;
  }
  EXPECT_EQ(tried, 10);
  EXPECT_EQ(solved, tried);
}

TEST_F(WholeBodyIkTest, FreeRotationTsrIsRespected) {
  // A support TSR (Eq. 7) on a 0.4 x 0.3 m table top 0.8 m high in front of the right hand: palm
  // flat on it anywhere, any rotation about the normal.
  const ik::WholeBodyIk solver(*robot_);
  ik::Request req;
  ik::Target t;
  t.end_effector = "right_hand";
  t.name = "support";
  t.tsr.X_SW.translation() = Eigen::Vector3d(0.35, -0.25, 0.8);
  t.tsr.bounds << -0.2, 0.2, -0.15, 0.15, 0, 0, 0, 0, 0, 0, -M_PI, M_PI;
  req.targets.push_back(t);
  const auto r = solver.solve(req);
  ASSERT_EQ(r.status, ik::Result::Status::solved) << r.solver_status;
  const Eigen::Isometry3d X_SE = check(solver, r.q, "right_hand", req.stability_margin_m);
  const Eigen::Vector3d p_w = X_SE.translation() - t.tsr.X_SW.translation();
  EXPECT_LE(std::abs(p_w.x()), 0.2 + 1e-3);
  EXPECT_LE(std::abs(p_w.y()), 0.15 + 1e-3);
  EXPECT_LT(std::abs(p_w.z()), 1e-3);
  EXPECT_GT(X_SE.linear().col(2).z(), std::cos(0.01)) << "z_eef along the table's normal";
}

TEST_F(WholeBodyIkTest, PoseHintsOfTheMapsSeedTheSolver) {
  // A TSR whose centre lies 0.9 m beyond the reach of the hand, with bounds that still hold a
  // reachable pose, given as the maps would propose it: solved from the first two seeds (the DLS
  // towards the centre, then the DLS towards the hint), inside the bounds.
  afford::reachability::GenerationOptions o;
  const afford::reachability::Generator gen(*robot_, o);
  const ik::WholeBodyIk solver(*robot_);
  uint64_t i = 0;
  auto s = gen.sample(i);
  while (!s.valid || s.quality < 0.3) s = gen.sample(++i);
  ik::Request req;
  ik::Target t;
  t.end_effector = "right_hand";
  t.name = "hinted";
  t.tsr.X_SW = s.X_SE;
  t.tsr.X_SW.translation() += s.X_SE.linear() * Eigen::Vector3d(0.9, 0, 0);
  t.tsr.bounds.row(0) << -1.0, 0.0;  // along the TSR's x: the sampled pose is at -0.9
  t.pose_hints = {s.X_SE};
  req.targets.push_back(t);
  req.max_seeds = 0;
  const auto r = solver.solve(req);
  ASSERT_EQ(r.status, ik::Result::Status::solved) << r.solver_status;
  EXPECT_LE(r.seeds_tried, 2);
  const Eigen::Isometry3d X_SE = check(solver, r.q, "right_hand", req.stability_margin_m);
  const Eigen::Vector3d p_w = t.tsr.X_SW.inverse() * X_SE.translation();
  EXPECT_GE(p_w.x(), -1.0 - 1e-3);
  EXPECT_LE(p_w.x(), 1e-3);
  EXPECT_LT(p_w.tail<2>().norm(), 1e-3);
  t.pose_hints[0].translation().x() = std::nan("");
  req.targets = {t};
  EXPECT_THROW(solver.solve(req), std::invalid_argument);
}

TEST_F(WholeBodyIkTest, EitherFootSteps) {
  // Issue 17: a step of either foot with the hand of its side, the other sole standing (the
  // stepping samples of the reachability generator stand on it too: feasible by construction).
  const ik::WholeBodyIk solver(*robot_);
  using Case = std::tuple<std::string, std::string, std::string>;  // steps, hand, stands
  for (const auto& [foot, hand, stand] : std::vector<Case>{
           {"right_foot", "right_hand", "left_foot"}, {"left_foot", "left_hand", "right_foot"}}) {
    afford::reachability::GenerationOptions o;
    o.end_effector = foot;
    const afford::reachability::Generator gen(*robot_, o);
    const auto& m = robot_->model;
    const auto& standing = robot_->description.end_effector(stand);
    const Eigen::Isometry3d X_S_stand =
        stand == "left_foot" ? solver.X_S_left_sole() : solver.X_S_right_sole();
    const rb::Root root{standing.link, X_S_stand * standing.X_LE.inverse()};
    rb::RobotData d(m);
    int solved = 0, tried = 0;
    for (uint64_t i = 0; tried < 5 && i < 200000; ++i) {
      const auto s = gen.sample(i);
      if (!s.valid || s.quality < 0.3) continue;
      ++tried;
      rb::forward_kinematics(m, d, s.q, root);
      const auto& h = robot_->description.end_effector(hand);
      ik::Request req;
      ik::Target tf, th;
      tf.end_effector = foot;
      tf.name = foot;
      tf.tsr.X_SW = s.X_SE;
      th.end_effector = hand;
      th.name = hand;
      th.tsr.X_SW = rb::frame_pose(m, d, h.link) * h.X_LE;
      req.targets = {tf, th};
      EXPECT_EQ(solver.root(req).link, standing.link) << foot;
      const auto r = solver.solve(req);
      EXPECT_EQ(r.status, ik::Result::Status::solved) << foot << " sample " << i;
      if (r.status != ik::Result::Status::solved) continue;
      ++solved;
      // Independently: the foot where asked, the CoM over the standing sole.
      rb::forward_kinematics(m, d, r.q, root);
      const auto& f = robot_->description.end_effector(foot);
      EXPECT_LT(
          ((rb::frame_pose(m, d, f.link) * f.X_LE).translation() - s.X_SE.translation()).norm(),
          1e-3);
      std::vector<Eigen::Vector3d> sole;
      for (const auto& c : standing.contacts_E) sole.push_back(X_S_stand * c);
      EXPECT_GE(rb::signed_distance(rb::support_polygon(sole), rb::center_of_mass(m, d).head<2>()),
                req.stability_margin_m - 1e-4)
          << foot;
    }
    EXPECT_EQ(tried, 5) << foot;
    EXPECT_GE(solved, 4) << foot;  // ik_bench: 95 % of such steps within 1 s
  }
  ik::Request both;
  both.targets.resize(2);
  both.targets[0].end_effector = "left_foot";
  both.targets[1].end_effector = "right_foot";
  EXPECT_THROW(solver.solve(both), std::invalid_argument);
}

// A target of the right hand's TCP at a point, in any orientation.
ik::Target right_hand_at(const std::string& name, const Eigen::Vector3d& p_S) {
  ik::Target t;
  t.end_effector = "right_hand";
  t.name = name;
  t.tsr.X_SW.translation() = p_S;
  t.tsr.bounds.bottomRows(3) << -M_PI, M_PI, -M_PI / 2, M_PI / 2, -M_PI, M_PI;
  return t;
}

TEST_F(WholeBodyIkTest, ATargetBehindAWallIsNotSolved) {
  // A pose the right hand reaches stably (a generator sample), 0.35 m or more ahead; a 5 cm wall
  // (a perceived plane's obstacle) 10 cm in front of the TCP: the arm would have to pass through.
  afford::reachability::GenerationOptions o;
  const afford::reachability::Generator gen(*robot_, o);
  const ik::WholeBodyIk solver(*robot_);
  uint64_t i = 0;
  auto s = gen.sample(i);
  while (!s.valid || s.quality < 0.3 || s.X_SE.translation().x() < 0.35) s = gen.sample(++i);
  ik::Request req;
  req.targets.push_back(right_hand_at("behind", s.X_SE.translation()));
  req.time_budget_s = 1.0;
  const auto free = solver.solve(req);
  ASSERT_EQ(free.status, ik::Result::Status::solved) << "without the wall";
  EXPECT_TRUE(std::isinf(free.scene_clearance_m)) << "no scene: no clearance";
  ik::Obstacle wall;
  wall.name = "wall";
  wall.shape = {rb::CollisionShape::Kind::box, Eigen::Matrix3d::Identity(),
                Eigen::Vector3d(s.X_SE.translation().x() - 0.1 - 0.025, 0, 1.1),
                Eigen::Vector3d(ik::kPlaneObstacleThicknessM, 4.0, 2.2)};
  req.obstacles = {wall};
  const auto blocked = solver.solve(req);
  EXPECT_EQ(blocked.status, ik::Result::Status::infeasible);
  for (const auto& res : blocked.residuals)
    if (!res.satisfied()) std::printf("behind the wall: %s %.4f\n", res.name.c_str(), res.value);
  // The same wall 0.3 m beyond the target is no obstacle: solved, clear of it.
  req.obstacles[0].shape.p.x() = s.X_SE.translation().x() + 0.3;
  const auto clear = solver.solve(req);
  ASSERT_EQ(clear.status, ik::Result::Status::solved);
  EXPECT_GT(clear.scene_clearance_m, 0.05) << clear.scene_clearance_between;
  EXPECT_LT(clear.scene_clearance_m, 0.35);
  ASSERT_EQ(clear.X_SE.size(), 1u);
  EXPECT_LT((clear.X_SE[0].translation() - s.X_SE.translation()).norm(), 1e-3);
}

TEST_F(WholeBodyIkTest, AnElbowInTheWayIsSolvedByAnotherArmPosture) {
  // A hand position (any orientation) solved without a scene; then a 10 cm box where that
  // solution's elbow was, clear of the hand. The posture cost alone leads every seed back to that
  // elbow: the IK must find another posture of the arm's redundancy (the swing door's lean: the
  // forearm in a neighbouring plane), clear of the box.
  afford::reachability::GenerationOptions o;
  const afford::reachability::Generator gen(*robot_, o);
  const ik::WholeBodyIk solver(*robot_);
  const auto& m = robot_->model;
  const auto& lf = robot_->description.end_effector("left_foot");
  const rb::Root root{lf.link, solver.X_S_left_sole() * lf.X_LE.inverse()};
  const int forearm = m.link_index("r_forearm");
  ik::SceneRules depth;  // the plain depth of every link in the box
  depth.collision_tolerance_m = 0;
  int solved = 0, tried = 0;
  for (uint64_t i = 0; tried < 4; ++i) {
    const auto s = gen.sample(i);
    if (!s.valid || s.quality < 0.3 || s.X_SE.translation().x() < 0.35) continue;
    ik::Request req;
    req.targets.push_back(right_hand_at("reach", s.X_SE.translation()));
    const auto free = solver.solve(req);
    if (free.status != ik::Result::Status::solved) continue;
    rb::RobotData d(m);
    rb::forward_kinematics(m, d, free.q, root);
    const Eigen::Vector3d p_elbow = rb::frame_pose(m, d, forearm).translation();
    ik::Obstacle box;
    box.name = "box";
    box.shape = {rb::CollisionShape::Kind::box, Eigen::Matrix3d::Identity(), p_elbow,
                 Eigen::Vector3d::Constant(0.1)};
    req.obstacles = {box};
    ASSERT_GT(ik::worst_penetration(rb::link_shapes(m, d), req.obstacles, depth).value_m, 0.02)
        << "the first solution's elbow is in the box";
    ++tried;
    const auto r = solver.solve(req);
    std::printf("target %d: elbow box: %s, %d seed(s), clearance %.3f m (%s)\n", tried,
                ik::to_string(r.status), r.seeds_tried, r.scene_clearance_m,
                r.scene_clearance_between.c_str());
    if (r.status != ik::Result::Status::solved) continue;
    ++solved;
    EXPECT_GT(r.seeds_tried, 1) << "the first seed is the colliding posture";
    rb::forward_kinematics(m, d, r.q, root);
    EXPECT_LE(ik::worst_penetration(rb::link_shapes(m, d), req.obstacles, depth).value_m,
              req.collision_tolerance_m + 1e-9)
        << "clear of the box (the test's own check)";
    const auto& e = robot_->description.end_effector("right_hand");
    EXPECT_LT(((rb::frame_pose(m, d, e.link) * e.X_LE).translation() - s.X_SE.translation()).norm(),
              1e-3);
  }
  EXPECT_GE(solved, 3) << "of 4 targets";
}

// A perceived plane's obstacle box (as ik::obstacles_of makes it): its surface at p_S facing
// -x (towards a robot at the origin), sides_m along z and y, the box behind the surface.
ik::Obstacle facing_plane(int id, const Eigen::Vector3d& p_S, const Eigen::Vector2d& sides_m,
                          double yaw_rad = 0) {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d::UnitZ();
  R.col(1) = Eigen::Vector3d::UnitY();
  R.col(2) = -Eigen::Vector3d::UnitX();
  R = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
  ik::Obstacle o;
  o.name = "p" + std::to_string(id) + " plane";
  o.primitive = id;
  o.shape = {rb::CollisionShape::Kind::box, R, p_S - R.col(2) * (ik::kPlaneObstacleThicknessM / 2),
             Eigen::Vector3d(sides_m.x(), sides_m.y(), ik::kPlaneObstacleThicknessM)};
  return o;
}

TEST(Scene, ASecondPerceptionOfTheTouchedSurfaceIsTouchedToo) {
  // The swing door's locked wing (p2, the hand's target), and the wall beside it as afford-memory
  // once fused it (p7): 4 cm in front of the wing, its outline grown over the wing. A hand on the
  // wing is inside the wall's box; the wall is a second perception of the wing's surface.
  const auto wing = facing_plane(2, {0.58, 0.30, 1.0}, {2.0, 0.6});
  const auto merged_wall = facing_plane(7, {0.54, 1.05, 1.3}, {2.6, 2.5});
  const auto real_wall = facing_plane(8, {0.43, 0.3, 1.0}, {2.0, 0.6});     // 15 cm before it
  const auto beside = facing_plane(9, {0.54, 1.5, 1.3}, {2.6, 1.6});        // y 0.7..2.3
  const auto tilted = facing_plane(10, {0.56, 0.3, 1.0}, {2.0, 0.6}, 0.5);  // 29 degrees off
  ik::Obstacle post = wing;  // a cylinder's capsule of the same primitive id range
  post.primitive = 11;
  post.shape.kind = rb::CollisionShape::Kind::capsule;
  post.shape.size = {0.05, 1.0, 0};
  const std::vector<ik::Obstacle> scene{wing, merged_wall, real_wall, beside, tilted, post};
  EXPECT_EQ(ik::second_perceptions(scene, 2), (std::vector<int>{7}));
  EXPECT_EQ(ik::second_perceptions(scene, 7), (std::vector<int>{2, 9}))
      << "the wall's own other perception beside the wing, too";
  EXPECT_TRUE(ik::second_perceptions(scene, 11).empty()) << "a cylinder is no plane";
  EXPECT_TRUE(ik::second_perceptions(scene, 42).empty()) << "no such primitive";

  // A link inside the merged wall: checked, unless the rules ignore that pair.
  const rb::LinkShape forearm{
      5,
      {rb::CollisionShape::Kind::capsule,
       Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix(),  // along x
       Eigen::Vector3d(0.50, 0.3, 1.0), Eigen::Vector3d(0.04, 0.2, 0)}};
  ik::SceneRules rules;
  const auto hit = ik::worst_penetration({forearm}, {merged_wall}, rules);
  EXPECT_GT(hit.value_m, 0.01);
  rules.ignored.emplace_back(5, 7);
  EXPECT_EQ(ik::worst_penetration({forearm}, {merged_wall}, rules).value_m, 0.0);
  EXPECT_TRUE(std::isinf(ik::smallest_clearance({forearm}, {merged_wall}, rules).value_m));
  EXPECT_GT(ik::worst_penetration({forearm}, {real_wall}, rules).value_m, 0.01)
      << "the wall before the wing is still an obstacle";
}

// The worst depth of a link in the obstacles on the joint line a -> b (ends excluded), sampled
// finer than the IK does (0.005 rad): the test's own check of Request::check_path.
double path_depth(const ik::WholeBodyIk& solver, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                  const std::vector<ik::Obstacle>& obstacles, const rb::Robot& robot) {
  const auto& m = robot.model;
  const auto& lf = robot.description.end_effector("left_foot");
  const rb::Root root{lf.link, solver.X_S_left_sole() * lf.X_LE.inverse()};
  ik::SceneRules rules;  // the soles stand on nothing here: every link is checked
  rules.collision_tolerance_m = 0;
  rb::RobotData d(m);
  const int n = std::max(2, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / 0.005)));
  double worst = 0;
  for (int i = 1; i < n; ++i) {
    rb::forward_kinematics(m, d, a + (b - a) * (static_cast<double>(i) / n), root);
    worst = std::max(worst, ik::worst_penetration(rb::link_shapes(m, d), obstacles, rules).value_m);
  }
  return worst;
}

TEST_F(WholeBodyIkTest, APathThroughAnObstacleIsRefused) {
  // From one stable right-hand pose to a target 0.3 m or more across: solved without a scene, the
  // joint line's middle is where a box (10 cm) goes, clear of both ends. With check_path the IK
  // must not answer with a line through it: solved on another route (the test checks it itself),
  // or refused, naming the path.
  afford::reachability::GenerationOptions o;
  const afford::reachability::Generator gen(*robot_, o);
  const ik::WholeBodyIk solver(*robot_);
  uint64_t i = 0;
  auto a = gen.sample(i);
  while (!a.valid || a.X_SE.translation().x() < 0.35) a = gen.sample(++i);
  auto b = gen.sample(++i);
  while (!b.valid || b.quality < 0.3 || (b.X_SE.translation() - a.X_SE.translation()).norm() < 0.3)
    b = gen.sample(++i);
  ik::Request req;
  req.targets.push_back(right_hand_at("across", b.X_SE.translation()));
  req.initial = a.q;
  req.time_budget_s = 2.0;
  const auto direct = solver.solve(req);
  ASSERT_EQ(direct.status, ik::Result::Status::solved);
  // The box around the hand half way along the direct line.
  const auto& m = robot_->model;
  const auto& lf = robot_->description.end_effector("left_foot");
  rb::RobotData d(m);
  rb::forward_kinematics(m, d, 0.5 * (a.q + direct.q),
                         rb::Root{lf.link, solver.X_S_left_sole() * lf.X_LE.inverse()});
  const int hand = ik::shaped_link(m, robot_->description.end_effector("right_hand").link);
  ik::Obstacle box;
  box.name = "box";
  box.shape = {rb::CollisionShape::Kind::box, Eigen::Matrix3d::Identity(),
               rb::frame_pose(m, d, hand).translation(), Eigen::Vector3d::Constant(0.1)};
  req.obstacles = {box};
  ASSERT_GT(path_depth(solver, a.q, direct.q, req.obstacles, *robot_), 0.01) << "through the box";
  const auto ends = solver.residuals(direct.q, req, nullptr);
  for (const auto& r : ends) EXPECT_TRUE(r.satisfied()) << "the direct end is clear: " << r.name;
  req.check_path = true;
  const auto path = solver.path_residuals(direct.q, req);
  ASSERT_EQ(path.size(), 2u);
  EXPECT_GT(path[0].value, 0.01) << path[0].name;
  EXPECT_NE(path[0].name.find("/ box at"), std::string::npos) << path[0].name;

  const auto checked = solver.solve(req);
  if (checked.status == ik::Result::Status::solved) {
    EXPECT_LE(path_depth(solver, a.q, checked.q, req.obstacles, *robot_),
              req.collision_tolerance_m + 0.01)
        << "another route, clear of the box (1 cm: the IK samples every 0.02 rad, ~1.5 cm of "
           "hand travel)";
  } else {
    bool named = false;
    for (const auto& r : checked.residuals)
      named |= !r.satisfied() && r.name.rfind("path:", 0) == 0;
    EXPECT_TRUE(named) << "refused for its path";
  }
  std::printf("with check_path: %s, %d seed(s)\n", ik::to_string(checked.status),
              checked.seeds_tried);
  req.initial.resize(0);
  EXPECT_THROW(solver.solve(req), std::invalid_argument) << "a path needs its start";
}

TEST_F(WholeBodyIkTest, UnreachableTargetIsInfeasibleWithinItsBudget) {
  const ik::WholeBodyIk solver(*robot_);
  ik::Request req;
  ik::Target t;
  t.end_effector = "right_hand";
  t.name = "far";
  t.tsr.X_SW.translation() = Eigen::Vector3d(3.0, 0.0, 1.0);  // 3 m ahead
  req.targets.push_back(t);
  req.time_budget_s = 0.5;
  // The budget is on the solving thread's CPU clock (Options::budget_clock): a busy machine
  // stretches the wall time (1.9 s once beside a sanitizer run), not this.
  const auto cpu_s = [] {
    timespec ts{};
    ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  const double t0 = cpu_s();
  const auto r = solver.solve(req);
  const double s = cpu_s() - t0;
  EXPECT_EQ(r.status, ik::Result::Status::infeasible);
  EXPECT_LT(s, ik::effective_budget_s(1.5))
      << "within the budget (0.5 s of CPU, more in an instrumented build) plus one iteration";
  EXPECT_GE(r.seeds_tried, 1);
  bool reported = false;
  for (const auto& res : r.residuals) reported |= res.name == "far position" && res.value > 1.0;
  EXPECT_TRUE(reported) << "the best residuals name the target and how far it is";
  // Unknown end effectors and unsupported TSRs are usage errors.
  t.end_effector = "tentacle";
  ik::Request bad;
  bad.targets.push_back(t);
  EXPECT_THROW(solver.solve(bad), rb::ModelError);
  t.end_effector = "right_hand";
  t.tsr.bounds(3, 1) = 0.3;  // roll in [0, 0.3]
  bad.targets = {t};
  EXPECT_THROW(solver.solve(bad), std::invalid_argument);
}

}  // namespace
