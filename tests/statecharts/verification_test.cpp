// The verification of Sec. 5 / Fig. 12 in virtual time, everything real but DDS and CAN: the
// verification statechart run by its host (afford::verification::Verifier) on the lean hypotheses
// that perception and the affordance rules find on the swing door (the robot's head camera,
// coarse reachability maps), the pre-contact configuration from the whole-body IK, the robot
// simulation moving the arm, the contact simulation giving the wrench (delayed by 30 ms like the
// sensor pipeline). The locked wing is verified, the free wing rejected; every safety abort (stale
// wrench, overforce, IK failure, timeout, operator stop) ends with the hand retracted and one
// "aborted" result naming the reason. On the staircase, the hold of the right handrail (a bar, not
// a plane: the palm pressing on it from above) is verified, and the same rail loose on its posts
// is rejected. The same Verifier runs in afford-verify.
#include <algorithm>
#include <cmath>
#include <deque>

#include <gtest/gtest.h>

#include <afford/affordances/hypotheses.hpp>
#include <afford/affordances/rules.hpp>
#include <afford/ik/ik.hpp>
#include <afford/perception/segmentation.hpp>
#include <afford/reachability/generator.hpp>
#include <afford/reachability/map_store.hpp>
#include <afford/sim/contact.hpp>
#include <afford/sim/robot_sim.hpp>
#include <afford/verification/verifier.hpp>

#include "scene_accuracy.hpp"

namespace {

namespace sc = afford::statechart;
namespace sim = afford::sim;
namespace ver = afford::verification;
namespace reach = afford::reachability;
namespace aff = afford::affordances;
using namespace std::chrono_literals;

const std::string kChart = std::string(AFFORD_STATECHARTS_DIR) + "/verification/verification.scxml";
const std::string kScenes = AFFORD_SCENES_DIR;
const std::string kRobot = std::string(AFFORD_ROBOT_MODELS_DIR) + "/armar4_like/armar4_like.yaml";

constexpr double kTick_s = 0.01;      // robot simulation and state: 100 Hz, like afford-sim-robot
constexpr int kSensorDelayTicks = 3;  // robot state -> contact -> CAN sensor -> driver -> verifier
const Eigen::Vector3d kStance_W(0.9, 0.0, 0.0);  // where the robot stands (the scene's robot_head)
// Before the first step next to the right handrail (the staircase scene's robot_head_step).
const Eigen::Vector3d kStairsStance_W(0.65, -0.25, 0.0);

// Where a verification runs: a scene and the robot's stance in it.
struct Site {
  const sim::Scene* scene;
  Eigen::Vector3d stance_W;
};

enum class Fault {
  none,
  stale_wrench,
  ik_fails,
  ik_fails_first_stream,
  robot_frozen,
  operator_stop
};

struct Wings {
  ver::Candidate locked, free;
};

// What the robot standing at stance_W sees from a scene camera: the hypotheses of the rules and
// maps, and the perceived scene as the IK's obstacles.
struct Seen {
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  std::vector<aff::Hypothesis> hypotheses;
  std::vector<afford::ik::Obstacle> obstacles;
};

Seen perceive(const sim::Scene& scene, const std::string& camera, const Eigen::Vector3d& stance_W,
              std::shared_ptr<const reach::MapStore> maps, const afford::robot::Robot& robot) {
  const auto primitives = afford::perception::Segmenter()
                              .segment(afford::test::render_cloud(scene, camera, 3),
                                       afford::test::up_in_camera(scene, camera))
                              .primitives;
  Seen seen;
  seen.X_WS.translation() = stance_W;
  const Eigen::Isometry3d X_SC = seen.X_WS.inverse() * scene.camera(camera).X_WC;
  const aff::HypothesisGenerator gen(
      aff::RuleSet::load(std::string(AFFORD_RULES_DIR) + "/table1.yaml"), robot.description,
      std::move(maps));
  seen.hypotheses = gen.generate(primitives, X_SC);
  seen.obstacles = afford::ik::obstacles_of(primitives, X_SC);
  return seen;
}

class Verification : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    robot_ = std::make_unique<afford::robot::Robot>(afford::robot::Robot::load(kRobot));
    const auto files =
        reach::generate_maps(*robot_, {reach::coarse_options("right_hand")},
                             "/tmp/afford-verification-" + std::to_string(::getpid()) + "-");
    const auto maps =
        std::make_shared<reach::MapStore>(files, robot_->model.name(), robot_->model.urdf_hash());
    scene_ = std::make_unique<sim::Scene>(sim::Scene::load(kScenes + "/swing-door.yaml"));
    const Seen seen = perceive(*scene_, "robot_head", kStance_W, maps, *robot_);
    const Eigen::Isometry3d& X_WS = seen.X_WS;
    // The reachable right-hand lean hypotheses: one per wing (left wing y > 0: locked).
    for (const auto& h : seen.hypotheses) {
      if (h.affordance != "lean" || !h.reachable || h.end_effector != "right_hand") continue;
      const Eigen::Vector3d c_W = X_WS * h.tsr.X_SW.translation();
      std::printf(
          "lean hypothesis %d at (%.2f, %.2f, %.2f) in W, extent %.2f x %.2f m, stability %.2f\n",
          h.id, c_W.x(), c_W.y(), c_W.z(), h.tsr.bounds(0, 1) - h.tsr.bounds(0, 0),
          h.tsr.bounds(1, 1) - h.tsr.bounds(1, 0), h.best_stability);
      auto& slot = c_W.y() > 0 ? locked_ : free_;
      if (slot) continue;
      slot = ver::candidate_of(h);
      slot->obstacles = seen.obstacles;  // the scene as perceived
    }
    rail_ = hold_of_right_rail(maps);
    for (const auto& f : files) std::remove(f.c_str());
  }
  static void TearDownTestSuite() {
    scene_.reset();
    stairs_.reset();
    robot_.reset();
  }

  // The reachable hold of the right hand on the right handrail (y = -0.45 in W), as perception and
  // the rules find it from the robot's head camera before the first step.
  static std::optional<ver::Candidate> hold_of_right_rail(
      std::shared_ptr<const reach::MapStore> maps) {
    stairs_ = std::make_unique<sim::Scene>(sim::Scene::load(kScenes + "/staircase.yaml"));
    const Seen seen = perceive(*stairs_, "robot_head_step", kStairsStance_W, maps, *robot_);
    const Eigen::Isometry3d& X_WS = seen.X_WS;
    for (const auto& h : seen.hypotheses) {
      if (h.affordance != "hold" || !h.reachable || h.end_effector != "right_hand") continue;
      const Eigen::Vector3d c_W = X_WS * h.tsr.X_SW.translation();
      std::printf("hold hypothesis %d at (%.2f, %.2f, %.2f) in W, stability %.2f\n", h.id, c_W.x(),
                  c_W.y(), c_W.z(), h.best_stability);
      if (std::abs(c_W.y() + 0.45) > 0.05) continue;
      auto c = ver::candidate_of(h);
      c.obstacles = seen.obstacles;
      return c;
    }
    return std::nullopt;
  }

  struct Run {
    std::vector<ver::Result> results;
    bool retracted = false;  // hand at or behind its pre-contact plane, no force, robot still
    double final_force_n = 0, max_force_n = 0;
    double joint_motion_force_n = 0;  // the most felt moving by joints to the pre-contact pose
    double home_error_rad = 0;        // largest joint difference between the start and the end
    std::vector<std::string> transitions;
    std::vector<uint64_t> plan_seeds;  // each IK request's random stream, in order
  };

  static Run verify(const std::vector<ver::Candidate>& candidates, Fault fault,
                    std::map<std::string, sc::Value> data = {}, Site site = {}) {
    if (!site.scene) site = {scene_.get(), kStance_W};
    Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
    X_WS.translation() = site.stance_W;
    sim::RobotSim robot(*robot_, X_WS);
    const Eigen::VectorXd q_home = robot.q();
    sim::ContactSim contact(*site.scene);
    const afford::ik::WholeBodyIk ik(*robot_);
    std::vector<int> arm;
    for (const char* g : {"torso", "right_arm"})
      for (int j : robot_->description.groups.at(g)) arm.push_back(j);
    const auto& names = robot_->model.joint_names();

    Run run;
    std::optional<std::pair<uint64_t, afford::ik::Request>> plan;
    ver::Actions actions;
    actions.plan = [&](uint64_t token, const afford::ik::Request& r) { plan.emplace(token, r); };
    actions.move_joints = [&](const std::vector<std::string>& joints,
                              const std::vector<Eigen::VectorXd>& points,
                              const std::vector<double>& times) {
      std::vector<sim::TrajectoryPoint> trajectory;
      for (size_t i = 0; i < points.size(); ++i) {
        Eigen::VectorXd q = robot.q();
        for (size_t k = 0; k < joints.size(); ++k)
          q[std::find(names.begin(), names.end(), joints[k]) - names.begin()] =
              points[i][static_cast<long>(k)];
        trajectory.push_back({q, times[i]});
      }
      robot.follow(trajectory);
    };
    actions.move_cartesian = [&](const std::string& eef, const Eigen::Vector3d& v, double d) {
      robot.move_cartesian(eef, v, d, arm);
    };
    actions.stop = [&] { robot.stop(); };
    actions.report = [&](const ver::Result& r) { run.results.push_back(r); };
    sc::Session::Hooks hooks;
    hooks.transition = [&](const std::string& from, const std::string& to, const std::string& e) {
      run.transitions.push_back(from + " -> " + to + " (" + e + ")");
    };
    // The chart runs in virtual time, the IK on the wall clock: its real-time budget (2 s) ran
    // out under stress-ng --cpu 2 ("IK failed" before any push), so it gets 20 s here.
    ver::Params params;
    params.ik_time_budget_s = 20;
    ver::Verifier v(sc::Statechart::load(kChart), params, actions, hooks);
    for (const auto& [k, x] : data) v.session().set_data(k, x);
    sc::Session::Clock::time_point t{};
    v.start(t);
    v.enqueue(candidates);

    std::deque<ver::Wrench> sensor;  // the pipeline's delay
    bool pushed = false;
    for (int tick = 0; tick < 6000 && run.results.size() < candidates.size(); ++tick) {
      t += std::chrono::milliseconds(10);
      if (plan) {  // the IK answers one cycle later (it is a service)
        auto [token, r] = *plan;
        plan.reset();
        run.plan_seeds.push_back(r.seed);
        if (fault == Fault::ik_fails || (fault == Fault::ik_fails_first_stream && r.seed == 1)) {
          r.targets[0].tsr.X_SW.translation().x() += 2.0;  // out of reach
          r.time_budget_s = 1.0;                           // refused as well in 1 s as in 20
        }
        const auto res = ik.solve(r);
        v.on_plan(token, res.status == afford::ik::Result::Status::solved, names, res.q,
                  res.solver_status, t);
      }
      if (fault != Fault::robot_frozen) robot.step(kTick_s);
      ver::RobotView state{
          robot.X_WS(), names, robot.q(), {}, robot.motion() != sim::RobotSim::Motion::idle};
      state.X_WE["right_hand"] = robot.X_WE("right_hand");
      v.on_robot(state, t);
      const auto c = contact.at(state.X_WE["right_hand"].translation());
      run.max_force_n = std::max(run.max_force_n, c.f_W.norm());
      if (v.session().in("move_pre"))
        run.joint_motion_force_n = std::max(run.joint_motion_force_n, c.f_W.norm());
      sensor.push_back(sim::ContactSim::wrench_at_sensor(c, state.X_WE["right_hand"]));
      pushed |= v.session().in("push");
      const bool stale = fault == Fault::stale_wrench && pushed;
      if (sensor.size() > kSensorDelayTicks) {
        if (!stale) v.on_wrench(sensor.front(), t);
        sensor.pop_front();
      }
      if (fault == Fault::operator_stop && v.session().in("push")) v.on_event({"stop", {}}, t);
      v.advance(t);
    }
    for (int tick = 0; tick < 20; ++tick) robot.step(kTick_s);  // nothing moves on after the report
    const Eigen::Vector3d p = robot.X_WE("right_hand").translation();
    run.final_force_n = contact.at(p).f_W.norm();
    run.home_error_rad = (robot.q() - q_home).cwiseAbs().maxCoeff();
    bool behind = true;
    for (const auto& r : run.results)
      if (r.p_W_contact.norm() > 0) behind &= (p - r.p_W_contact).dot(r.approach_W) < -0.01;
    run.retracted = run.final_force_n == 0 && robot.motion() == sim::RobotSim::Motion::idle &&
                    behind && v.session().in("idle");
    return run;
  }

  static std::unique_ptr<afford::robot::Robot> robot_;
  static std::unique_ptr<sim::Scene> scene_, stairs_;
  static std::optional<ver::Candidate> locked_, free_, rail_;
};
std::unique_ptr<afford::robot::Robot> Verification::robot_;
std::unique_ptr<sim::Scene> Verification::scene_, Verification::stairs_;
std::optional<ver::Candidate> Verification::locked_, Verification::free_, Verification::rail_;

void print(const ver::Result& r) {
  std::printf(
      "hypothesis %d: %s (%s), peak %.1f N, displacement %.2f mm, contact at %.1f N, %.2f s, %zu "
      "profile points, aimed at (%.3f, %.3f, %.3f) in W\n",
      r.hypothesis_id, r.decision.c_str(), r.reason.c_str(), r.peak_force_n, r.displacement_m * 1e3,
      r.contact_force_n, r.duration_s, r.profile.size(), r.p_W_target.x(), r.p_W_target.y(),
      r.p_W_target.z());
}

TEST_F(Verification, LockedWingVerifiedFreeWingRejected) {
  ASSERT_TRUE(locked_ && free_) << "perception + affordances found no lean hypothesis on each wing";
  const auto run = verify({*locked_, *free_}, Fault::none);
  ASSERT_EQ(run.results.size(), 2u);
  for (const auto& r : run.results) print(r);
  const auto& l = run.results[0];
  EXPECT_EQ(l.hypothesis_id, locked_->id);
  EXPECT_EQ(l.decision, "verified") << l.reason;
  EXPECT_GE(l.peak_force_n, 20.0);
  EXPECT_LE(l.displacement_m, 0.01);
  EXPECT_GT(l.contact_force_n, 3.0);
  EXPECT_LE(l.profile.size(), 100u);
  EXPECT_GT(l.profile.size(), 10u);
  // The contact is on the locked wing's face (x = 1.48 in W), within the wing.
  EXPECT_NEAR(l.p_W_contact.x(), 1.48 - 0.01, 0.01);  // the probe's radius off the face
  EXPECT_GT(l.p_W_contact.y(), 0.0);
  EXPECT_NEAR(l.approach_W.x(), 1.0, 0.05);
  EXPECT_NEAR(l.p_W_target.x(), 1.48, 0.02) << "aimed at the face";
  EXPECT_LT((l.p_W_target - l.p_W_contact).norm(), 0.03) << "touched where it aimed";
  const auto& f = run.results[1];
  EXPECT_EQ(f.hypothesis_id, free_->id);
  EXPECT_EQ(f.decision, "rejected") << f.reason;
  EXPECT_LT(f.p_W_target.y(), -0.1) << "aimed at the free wing";
  // Both aimed edge_margin (0.1 m) inside what perception saw of the wing (its outline), so inside
  // the wing itself by as much: the locked wing spans y 0..0.6 m, the free one y -0.6..-0.013 m
  // (2 cm for the sensor noise on the outline).
  const double margin = ver::Params{}.edge_margin_m - 0.02;
  EXPECT_GT(l.p_W_target.y(), margin);
  EXPECT_LT(l.p_W_target.y(), 0.6 - margin);
  EXPECT_LT(f.p_W_target.y(), -0.013 - margin);
  EXPECT_GT(f.p_W_target.y(), -0.6 + margin);
  EXPECT_LT(run.max_force_n, 60.0) << "never pushed harder than f_max";
  // The joint motions' lines were checked against the perceived wings by the IK: none touches
  // anything (3 N: the chart's f_contact_n).
  EXPECT_LT(run.joint_motion_force_n, 3.0);
  EXPECT_TRUE(run.retracted);
  // Each try ends where its motion began: the next one starts like the first.
  EXPECT_LT(run.home_error_rad, 0.02);
}

TEST_F(Verification, AHandrailHoldIsVerifiedALooseRailRejected) {
  ASSERT_TRUE(rail_) << "perception + affordances found no reachable hold on the right handrail";
  const auto run = verify({*rail_}, Fault::none, {}, {stairs_.get(), kStairsStance_W});
  ASSERT_EQ(run.results.size(), 1u);
  const auto& r = run.results[0];
  print(r);
  EXPECT_EQ(r.decision, "verified") << r.reason;
  EXPECT_GE(r.peak_force_n, 20.0);
  EXPECT_LE(r.displacement_m, 0.01);
  // Pressed from above, square to the rail (its axis rises at 31.26 deg along +x): the approach is
  // down and forward, perpendicular to the axis.
  const double pitch = 31.26 * M_PI / 180;
  const Eigen::Vector3d axis_W(std::cos(pitch), 0, std::sin(pitch));
  EXPECT_NEAR(r.approach_W.dot(Eigen::Vector3d(std::sin(pitch), 0, -std::cos(pitch))), 1.0, 0.02)
      << r.approach_W.transpose();
  // The rail's axis passes (1.4, -0.45, 1.313): the target on its surface (r = 0.02 m), touched
  // there (the probe's 1 cm off it).
  const Eigen::Vector3d p0(1.4, -0.45, 1.313);
  const auto off_axis = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - p0;
    return (d - d.dot(axis_W) * axis_W).norm();
  };
  EXPECT_NEAR(off_axis(r.p_W_target), 0.02, 0.01) << r.p_W_target.transpose();
  EXPECT_NEAR(off_axis(r.p_W_contact), 0.03, 0.01) << r.p_W_contact.transpose();
  EXPECT_LT(run.joint_motion_force_n, 3.0) << "the joint motions touched nothing";
  // Back where the try began (the arm below the rail: not behind the contact along the approach).
  EXPECT_EQ(run.final_force_n, 0.0);
  EXPECT_LT(run.home_error_rad, 0.02);
  // The control: the same rail loose on its posts (it gives 1 cm at 3 N) is rejected.
  sim::Scene loose = *stairs_;
  for (auto& o : loose.objects)
    if (o.name == "handrail_right") o.physics = {sim::Physics::Kind::movable, 300.0, 0.05};
  const auto l = verify({*rail_}, Fault::none, {}, {&loose, kStairsStance_W});
  ASSERT_EQ(l.results.size(), 1u);
  print(l.results[0]);
  EXPECT_EQ(l.results[0].decision, "rejected") << l.results[0].reason;
  EXPECT_EQ(l.final_force_n, 0.0);
  EXPECT_LT(l.home_error_rad, 0.02);
}

TEST_F(Verification, EverySafetyAbortRetracts) {
  ASSERT_TRUE(locked_);
  struct Case {
    Fault fault;
    std::map<std::string, sc::Value> data;
    std::string reason;
  };
  const std::vector<Case> cases = {
      {Fault::stale_wrench, {}, "wrench stale"},
      {Fault::none, {{"f_max_n", 15.0}}, "force above f_max"},  // overforce before f_min is reached
      {Fault::ik_fails, {}, "IK failed"},
      {Fault::robot_frozen, {}, "timeout in move_pre"},
      {Fault::operator_stop, {}, "operator stop"},
  };
  for (const auto& c : cases) {
    const auto run = verify({*locked_}, c.fault, c.data);
    ASSERT_EQ(run.results.size(), 1u) << c.reason;
    print(run.results[0]);
    EXPECT_EQ(run.results[0].decision, "aborted") << c.reason;
    EXPECT_EQ(run.results[0].reason, c.reason);
    EXPECT_TRUE(run.retracted) << c.reason << ": the hand is left pushing (" << run.final_force_n
                               << " N)";
    EXPECT_LT(run.home_error_rad, 0.02) << c.reason << ": not back where the try began";
    EXPECT_EQ(std::count_if(
                  run.transitions.begin(), run.transitions.end(),
                  [](const std::string& s) { return s.find("-> retract") != std::string::npos; }),
              1)
        << c.reason;
    if (c.reason == "force above f_max") {
      // The hand goes on for the sensing latency and the robot's reaction (two cycles) at no more
      // than the push speed into the 20 kN/m contact; one more sample's rise above the limit.
      const double stiffness = sim::ContactParams{}.contact_stiffness_n_per_m;
      const double v = ver::Params{}.push_speed_max_mps;
      const double overshoot = stiffness * v * (kSensorDelayTicks + 3) * kTick_s;
      EXPECT_LT(run.max_force_n, 15.0 + overshoot) << "stopped within the latency";
    }
  }
}

TEST_F(Verification, AFailedPlanIsTriedAgainOnAnotherStream) {
  ASSERT_TRUE(locked_);
  // The first plan's via pose cannot be solved: the second plan (the IK's next random stream)
  // solves the via and the pre-contact pose and the push verifies the wing.
  const auto run = verify({*locked_}, Fault::ik_fails_first_stream);
  ASSERT_EQ(run.results.size(), 1u);
  EXPECT_EQ(run.results[0].decision, "verified") << run.results[0].reason;
  EXPECT_EQ(run.plan_seeds, (std::vector<uint64_t>{1, 2, 2, 2, 2, 2}))
      << "via fails; via, then the approach_steps (4) towards the pre-contact pose";
  // Each answer that does not end the plan shows as progress (the retry, the via pose, 3 steps).
  EXPECT_EQ(std::count_if(
                run.transitions.begin(), run.transitions.end(),
                [](const std::string& t) { return t.find("(ik.progress)") != std::string::npos; }),
            5);
  // Every plan failing ends "IK failed" after ik_attempts plans (the via pose each time).
  const auto failed = verify({*locked_}, Fault::ik_fails);
  ASSERT_EQ(failed.results.size(), 1u);
  EXPECT_EQ(failed.results[0].reason, "IK failed");
  EXPECT_EQ(failed.plan_seeds, (std::vector<uint64_t>{1, 2, 3}));
}

TEST(VerificationProfile, ResampleKeepsEndsAndPeak) {
  std::vector<ver::ForceSample> p;
  for (int i = 0; i <= 1000; ++i) p.push_back({i * 0.01, i == 537 ? 99.0 : 0.01 * i, 0});
  const auto r = ver::resample(p, 100);
  ASSERT_EQ(r.size(), 100u);
  EXPECT_DOUBLE_EQ(r.front().t_s, 0.0);
  EXPECT_DOUBLE_EQ(r.back().t_s, 10.0);
  EXPECT_DOUBLE_EQ(
      std::max_element(r.begin(), r.end(), [](auto& a, auto& b) { return a.force_n < b.force_n; })
          ->force_n,
      99.0);
  for (size_t i = 1; i < r.size(); ++i) EXPECT_GE(r[i].t_s, r[i - 1].t_s);
  EXPECT_EQ(ver::resample(p, 2000).size(), p.size());
}

}  // namespace
