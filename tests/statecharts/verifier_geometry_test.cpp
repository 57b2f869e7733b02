// Where the verifier pushes: a point kept inside a plane's perceived outline (keep_inside), and the
// pre-contact target built with it, for an outline smaller than its extent box (a surface seen in
// perspective and cut by the image border).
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
  ver::Actions none;
  none.plan = [](uint64_t, const afford::ik::Request&) {};
  none.move_joints = [](const auto&, const auto&, const auto&) {};
  none.move_cartesian = [](const std::string&, const Eigen::Vector3d&, double) {};
  none.stop = [] {};
  none.report = [](const ver::Result&) {};
  const ver::Verifier v(afford::statechart::Statechart::load(std::string(AFFORD_STATECHARTS_DIR) +
                                                             "/verification/verification.scxml"),
                        {}, none);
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
