// Where the verifier pushes: a point kept inside a plane's perceived outline (keep_inside), and the
// pre-contact target built with it, for an outline smaller than its extent box (a surface seen in
// perspective and cut by the image border); on a bar (a handrail's hold), the palm pressing on it
// from above at the push point's height along it, and a post pushed from the side it is seen from.
#include <numbers>

#include <gtest/gtest.h>

#include <afford/statechart/statechart.hpp>
#include <afford/verification/verifier.hpp>

namespace {

namespace ver = afford::verification;
using Eigen::Vector2d;

// Signed distance of p inside the convex counter-clockwise polygon (min over its edges).
double inside_by(const std::vector<Vector2d>& poly, const Vector2d& p) {
  double d = 1e9;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vector2d e = poly[(i + 1) % poly.size()] - poly[i];
    d = std::min(d, Vector2d(-e.y(), e.x()).normalized().dot(p - poly[i]));
  }
  return d;
}

// A trapezoid: 1.0 m wide at the bottom, 0.4 m at the top, 0.8 m high; its box is 1.0 x 0.8.
const std::vector<Vector2d> kTrapezoid{{-0.5, -0.4}, {0.5, -0.4}, {0.2, 0.4}, {-0.2, 0.4}};

TEST(KeepInside, APointWellInsideStays) {
  const Vector2d p(0.0, -0.1);
  EXPECT_TRUE(ver::keep_inside(kTrapezoid, p, 0.1).isApprox(p));
}

TEST(KeepInside, APointNearASlantedEdgeMovesInJustEnough) {
  // Inside the box shrunk by 0.1 (x <= 0.4, y <= 0.3), but outside the trapezoid's right edge.
  const Vector2d p(0.4, 0.3);
  ASSERT_LT(inside_by(kTrapezoid, p), 0.0);
  const Vector2d q = ver::keep_inside(kTrapezoid, p, 0.1);
  EXPECT_NEAR(inside_by(kTrapezoid, q), 0.1, 1e-9) << q.transpose();
}

TEST(KeepInside, OutsideComesInAndNarrowGivesTheCentroid) {
  const Vector2d q = ver::keep_inside(kTrapezoid, Vector2d(2.0, 2.0), 0.05);
  EXPECT_NEAR(inside_by(kTrapezoid, q), 0.05, 1e-9);
  // A strip 0.1 m wide cannot keep 0.1 m from both long edges: its centroid.
  const std::vector<Vector2d> strip{{0, 0}, {1, 0}, {1, 0.1}, {0, 0.1}};
  EXPECT_TRUE(ver::keep_inside(strip, Vector2d(0.9, 0.0), 0.1).isApprox(Vector2d(0.5, 0.05)));
  EXPECT_TRUE(ver::keep_inside({}, Vector2d(3, 4), 0.1).isApprox(Vector2d(3, 4)));
}

// A verifier whose actions do nothing: for its geometry alone.
ver::Verifier idle_verifier() {
  ver::Actions none;
  none.plan = [](uint64_t, const afford::ik::Request&) {};
  none.move_joints = [](const auto&, const auto&, const auto&) {};
  none.move_cartesian = [](const std::string&, const Eigen::Vector3d&, double) {};
  none.stop = [] {};
  none.report = [](const ver::Result&) {};
  return ver::Verifier(afford::statechart::Statechart::load(std::string(AFFORD_STATECHARTS_DIR) +
                                                            "/verification/verification.scxml"),
                       {}, none);
}

TEST(PreContactTarget, StaysInsideTheOutlineNotOnlyInsideTheBox) {
  ver::Candidate c;
  c.id = 7;
  c.affordance = "lean";
  c.end_effector = "right_hand";
  // The surface: a vertical plane 1 m ahead (W's z = -x of S, facing the robot), box 1.0 x 0.8.
  c.tsr.X_SW.linear() << 0, 0, -1, 1, 0, 0, 0, 1, 0;
  c.tsr.X_SW.translation() = Eigen::Vector3d(1.0, 0.0, 1.0);
  c.tsr.bounds.row(0) << -0.5, 0.5;
  c.tsr.bounds.row(1) << -0.4, 0.4;
  c.tsr.bounds.row(5) << -3.14, 3.14;
  c.outline_W = kTrapezoid;
  const auto v = idle_verifier();
  const Eigen::Vector3d p_S_hand(0.3, 0.0, 1.0);
  const Eigen::Vector3d p_S_at = c.tsr.X_SW * Eigen::Vector3d(0.45, 0.35, 0.0);  // past the edge
  Eigen::Vector3d n_S;
  const auto t = v.pre_contact_target(c, 0.05, p_S_hand, &n_S, &p_S_at);
  const Vector2d q(t.tsr.bounds(0, 0), t.tsr.bounds(1, 0));
  EXPECT_EQ(t.tsr.bounds(0, 0), t.tsr.bounds(0, 1));
  EXPECT_EQ(t.tsr.bounds(1, 0), t.tsr.bounds(1, 1));
  EXPECT_NEAR(inside_by(kTrapezoid, q), 0.1, 1e-9)
      << "edge_margin inside the outline: " << q.transpose();
  EXPECT_TRUE(n_S.isApprox(Eigen::Vector3d(-1, 0, 0))) << "the normal towards the hand";
  // Without an outline only the box counts: the point stays at the box's margin, off the surface.
  c.outline_W.clear();
  const auto box_only = v.pre_contact_target(c, 0.05, p_S_hand, &n_S, &p_S_at);
  EXPECT_LT(inside_by(kTrapezoid, Vector2d(box_only.tsr.bounds(0, 0), box_only.tsr.bounds(1, 0))),
            0.0);
}

// A hold region on a bar of radius 0.02 m (as afford-affordances makes it for the hold rule of
// Table 1: TCP y along the axis, the palm on the surface facing it), its axis through p_S along
// axis_S, 1.2 m long.
ver::Candidate bar(const Eigen::Vector3d& p_S, const Eigen::Vector3d& axis_S) {
  constexpr double kRadius_m = 0.02;
  ver::Candidate c;
  c.id = 3;
  c.affordance = "hold";
  c.end_effector = "right_hand";
  c.tsr.X_SW.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis_S).toRotationMatrix();
  c.tsr.X_SW.translation() = p_S;
  c.tsr.T_we.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()).matrix();
  c.tsr.T_we.translation() = kRadius_m * c.tsr.T_we.linear().col(2);
  c.tsr.bounds.row(2) << -0.6, 0.6;
  c.tsr.bounds.row(5) << -std::numbers::pi, std::numbers::pi;
  return c;
}

// The TCP pose of a one-pose target.
Eigen::Isometry3d pose_of(const afford::ik::Target& t) {
  const auto& b = t.tsr.bounds;
  return t.tsr.X_SW * Eigen::Translation3d(b(0, 0), b(1, 0), b(2, 0)) *
         Eigen::AngleAxisd(b(5, 0), Eigen::Vector3d::UnitZ()) * t.tsr.T_we;
}

TEST(PreContactTarget, AHandrailIsPressedFromAboveWhereThePushPointIs) {
  // A rail at the stair pitch (31.26 deg) rising along S's x, 1.0 m high at x = 0.6.
  const double pitch = 31.26 * std::numbers::pi / 180;
  const Eigen::Vector3d axis(std::cos(pitch), 0, std::sin(pitch)), p0(0.6, -0.4, 1.0);
  const auto c = bar(p0, axis);
  ASSERT_TRUE(ver::along_axis(c.tsr));
  const auto v = idle_verifier();
  const Eigen::Vector3d p_S_hand(0.3, -0.3, 0.9),
      p_S_at = p0 + 0.2 * axis + Eigen::Vector3d(0, -0.02, 0);
  Eigen::Vector3d n_S;
  const auto t = v.pre_contact_target(c, 0.05, p_S_hand, &n_S, &p_S_at);
  EXPECT_TRUE(t.tsr.bounds.isZero()) << "one pose";
  // The palm normal: up, square to the rail.
  EXPECT_TRUE(n_S.isApprox(Eigen::Vector3d(-std::sin(pitch), 0, std::cos(pitch)), 1e-9)) << n_S;
  const Eigen::Isometry3d X_SE = pose_of(t);
  EXPECT_NEAR(X_SE.linear().col(2).dot(n_S), 1.0, 1e-9) << "the palm faces the rail";
  EXPECT_NEAR(std::abs(X_SE.linear().col(1).dot(axis)), 1.0, 1e-9) << "the hand along the rail";
  // The touch point: on the surface, at the push point's height along the axis.
  const Eigen::Vector3d p = ver::touch_point(t, n_S, 0.05);
  EXPECT_NEAR((p - p0).dot(axis), 0.2, 1e-9);
  EXPECT_NEAR((p - p0 - (p - p0).dot(axis) * axis).norm(), 0.02, 1e-9) << "on the surface";
  EXPECT_NEAR((X_SE.translation() - p).dot(n_S), 0.05, 1e-9) << "offset off it";
  ASSERT_EQ(t.pose_hints.size(), 1u);
  EXPECT_TRUE(t.pose_hints[0].isApprox(X_SE));
  // A push point past the rail's end: edge_margin (0.1 m) inside it.
  const Eigen::Vector3d past = p0 + 0.9 * axis;
  const auto end = v.pre_contact_target(c, 0.05, p_S_hand, &n_S, &past);
  EXPECT_NEAR((ver::touch_point(end, n_S, 0.05) - p0).dot(axis), 0.5, 1e-9);
}

TEST(PreContactTarget, APostIsPushedFromWhereThePushPointLies) {
  const Eigen::Vector3d p0(0.8, -0.45, 0.5);
  const auto c = bar(p0, Eigen::Vector3d::UnitZ());
  const auto v = idle_verifier();
  const Eigen::Vector3d p_S_hand(0.3, -0.3, 0.9), p_S_at = p0 + Eigen::Vector3d(-0.02, 0, 0.3);
  Eigen::Vector3d n_S;
  const auto t = v.pre_contact_target(c, 0.05, p_S_hand, &n_S, &p_S_at);
  EXPECT_TRUE(n_S.isApprox(Eigen::Vector3d(-1, 0, 0), 1e-9)) << n_S;
  EXPECT_NEAR(ver::touch_point(t, n_S, 0.05).z(), 0.8, 1e-9);
  // A plane's region is not along an axis.
  ver::Candidate plane;
  plane.tsr.bounds.row(0) << -0.5, 0.5;
  plane.tsr.bounds.row(1) << -0.4, 0.4;
  EXPECT_FALSE(ver::along_axis(plane.tsr));
}

// The points a try pushes, plan by plan: the medoid of the best poses first, then the others
// nearest the hand first (a retry moves where the hand reaches more easily); no hints: the hand.
TEST(PushPoints, TheMedoidFirstThenNearestTheHand) {
  ver::Candidate c;
  for (const double y : {0.0, 0.1, 0.2, 0.3, 0.6}) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(0.6, y, 1.0);
    c.pose_hints.push_back(X);
  }
  const Eigen::Vector3d hand(0.3, 0.55, 1.0);
  const auto p = ver::push_points(c, hand);
  ASSERT_EQ(p.size(), 5u);
  EXPECT_NEAR(p[0].y(), 0.2, 1e-12) << "the medoid";
  EXPECT_NEAR(p[1].y(), 0.6, 1e-12) << "then the one nearest the hand";
  EXPECT_NEAR(p[2].y(), 0.3, 1e-12);
  EXPECT_NEAR(p[4].y(), 0.0, 1e-12);
  const auto none = ver::push_points(ver::Candidate{}, hand);
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none[0], hand);
}

}  // namespace
