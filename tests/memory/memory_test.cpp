// Issue 18, points 2 and 3 without DDS: the affordance memory's association, fusion, stable ids,
// forgetting only in view, and verification states that outlive re-perception.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include <afford/core/geometry.hpp>
#include <afford/memory/memory.hpp>
#include <afford/perception/outline.hpp>

#include "test_support.hpp"

namespace {

namespace mem = afford::memory;
namespace per = afford::perception;
constexpr double kDeg = std::numbers::pi / 180.0;

// A rectangle of size_m centred on X_WP's origin in its xy plane, as the perception would report
// it in the camera frame C (its normal: X_WP's z).
per::Primitive plane(int id, const Eigen::Isometry3d& X_WP, const Eigen::Vector2d& size_m,
                     const Eigen::Isometry3d& X_WC) {
  per::Primitive p;
  p.id = id;
  p.type = per::PrimitiveType::plane;
  const Eigen::Vector3d n = X_WP.linear().col(2), c = X_WP.translation();
  std::vector<Eigen::Vector3d> corners;
  for (const double sx : {-0.5, 0.5})
    for (const double sy : {-0.5, 0.5})
      corners.push_back(X_WP * Eigen::Vector3d(sx * size_m.x(), sy * size_m.y(), 0));
  per::set_outline(p, per::planar_outline(corners, c, n, X_WP.linear().col(0)));
  p.normal_S = n;
  p.offset_m = -n.dot(c);
  p.centroid_S = c;
  p.inliers = 1000;
  p.rms_m = 0.003;
  p.gravity = per::GravityRelation::horizontal_up;
  return per::expressed_in(p, X_WC.inverse());
}

// A table top from (lo) to (hi) in the world's xy at height z, tilted about x by tilt_rad.
per::Primitive table(int id, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double z,
                     const Eigen::Isometry3d& X_WC, double tilt_rad = 0.0) {
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.linear() = Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitX()).matrix();
  X_WP.translation() << 0.5 * (lo + hi), z;
  return plane(id, X_WP, hi - lo, X_WC);
}

// A horizontal bar (a handrail) of radius r along x, as seen in C.
per::Primitive rail(int id, double x0, double x1, double y, double z, double r,
                    const Eigen::Isometry3d& X_WC) {
  per::Primitive p;
  p.id = id;
  p.type = per::PrimitiveType::cylinder;
  p.axis_S = Eigen::Vector3d::UnitX();
  p.axis_point_S = Eigen::Vector3d(0.5 * (x0 + x1), y, z);
  p.length_m = x1 - x0;
  p.radius_m = r;
  p.X_SP.linear() << Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX();
  p.X_SP.translation() = p.axis_point_S;
  p.centroid_S = p.axis_point_S;
  p.extent_m = Eigen::Vector2d(2 * r, 2 * r);
  p.inliers = 300;
  p.rms_m = 0.002;
  return per::expressed_in(p, X_WC.inverse());
}

afford::affordances::Hypothesis hypothesis(int id, int primitive, const std::string& affordance) {
  afford::affordances::Hypothesis h;
  h.id = id;
  h.primitive = primitive;
  h.affordance = affordance;
  h.end_effector = "right_hand";
  h.reachable = true;
  h.best_stability = 0.6;
  return h;
}

// Frames from a robot standing at the world's origin (X_WS = identity) with its camera at X_WC.
mem::Frame frame(double t, const Eigen::Isometry3d& X_WC, std::vector<per::Primitive> prims,
                 std::vector<afford::affordances::Hypothesis> hs = {}) {
  mem::Frame f;
  f.stamp_s = t;
  f.X_SC = X_WC;
  f.primitives_C = std::move(prims);
  f.hypotheses_S = std::move(hs);
  return f;
}

// The camera 1.5 m before the world's origin and 1.5 m up, looking at a table there.
const Eigen::Isometry3d kCam = afford::look_at({-1.5, 0, 1.5}, {0, 0, 0.7});

TEST(Memory, TwoViewsOfOneTableBecomeOneEntryWithTheMergedOutline) {
  mem::AffordanceMemory m;
  // The left and the right half of a 1.2 m x 0.6 m top, overlapping by 0.2 m.
  auto r1 = m.update(frame(1.0, kCam, {table(0, {-0.3, -0.6}, {0.3, 0.1}, 0.7, kCam)}));
  EXPECT_EQ(r1.added, 1);
  auto r2 = m.update(frame(2.0, kCam, {table(0, {-0.3, -0.1}, {0.3, 0.6}, 0.702, kCam)}));
  EXPECT_EQ(r2.fused, 1);
  EXPECT_EQ(r2.added, 0);
  ASSERT_EQ(m.primitives().size(), 1u);
  const auto& e = m.primitives().front();
  EXPECT_EQ(e.id, r1.primitive_ids.at(0));
  EXPECT_EQ(e.id, r2.primitive_ids.at(0)) << "the id stays";
  EXPECT_EQ(e.observations, 2);
  EXPECT_DOUBLE_EQ(e.first_seen_s, 1.0);
  EXPECT_DOUBLE_EQ(e.last_seen_s, 2.0);
  EXPECT_NEAR(e.p_W.area_m2, 1.2 * 0.6, 1e-6) << "the merged outline";
  EXPECT_NEAR(e.p_W.extent_m.x(), 1.2, 1e-6);
  EXPECT_NEAR(e.p_W.extent_m.y(), 0.6, 1e-6);
  EXPECT_NEAR(e.p_W.centroid_S.z(), 0.701, 1e-9) << "the parameters averaged";
  EXPECT_NEAR(e.p_W.normal_S.z(), 1.0, 1e-9);
}

TEST(Memory, SurfacesThatDisagreeStayApart) {
  mem::AffordanceMemory m;
  m.update(frame(1.0, kCam, {table(0, {-0.3, -0.3}, {0.3, 0.3}, 0.7, kCam)}));
  // A tread 5 cm higher, a tilted board, a plane beside it beyond the gap, and a bar on the top.
  const auto r = m.update(frame(
      2.0, kCam,
      {table(0, {-0.3, -0.3}, {0.3, 0.3}, 0.75, kCam),
       table(1, {-0.3, -0.3}, {0.3, 0.3}, 0.7, kCam, 15 * kDeg),
       table(2, {-0.3, 0.4}, {0.3, 0.9}, 0.7, kCam), rail(3, -0.3, 0.3, 0.0, 0.72, 0.02, kCam)}));
  EXPECT_EQ(r.fused, 0);
  EXPECT_EQ(r.added, 4);
  // Within the tolerances, each one joins its own.
  const auto r2 = m.update(frame(3.0, kCam,
                                 {table(0, {-0.2, -0.3}, {0.3, 0.3}, 0.74, kCam),
                                  table(1, {-0.3, -0.3}, {0.3, 0.3}, 0.7, kCam, 12 * kDeg),
                                  table(2, {-0.3, 0.37}, {0.3, 0.9}, 0.7, kCam),
                                  rail(3, 0.2, 0.8, 0.01, 0.725, 0.025, kCam)}));
  EXPECT_EQ(r2.fused, 4);
  EXPECT_EQ(r2.added, 0);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(r2.primitive_ids.at(i), r.primitive_ids.at(i)) << i;
  const auto* bar = m.primitive(r.primitive_ids.at(3));
  ASSERT_NE(bar, nullptr);
  EXPECT_NEAR(bar->p_W.length_m, 1.1, 0.01) << "the axis segments' union";
  EXPECT_NEAR(bar->p_W.radius_m, 0.0225, 1e-9);
}

TEST(Memory, WhatIsOutOfViewIsKeptWhatIsInViewAndGoneIsForgotten) {
  mem::AffordanceMemory m;
  const auto r = m.update(frame(1.0, kCam,
                                {table(0, {-0.3, -0.3}, {0.3, 0.3}, 0.7, kCam),
                                 table(1, {-0.3, 1.0}, {0.3, 1.4}, 0.4, kCam)}));
  const uint32_t top = r.primitive_ids.at(0), side = r.primitive_ids.at(1);
  // The head turns away (to -y): neither is in view for ten frames, and both stay.
  const auto away = afford::look_at({-1.5, 0, 1.5}, {0, -3, 0.7});
  EXPECT_FALSE(mem::in_view(m.primitive(top)->p_W, away, m.options().view, {}));
  for (int k = 0; k < 10; ++k) m.update(frame(2.0 + k, away, {}));
  EXPECT_EQ(m.primitives().size(), 2u);
  // Back at the table, which is gone: forgotten after forget_after_misses frames in view; the
  // other, out of this view (too far left), stays.
  ASSERT_TRUE(mem::in_view(m.primitive(top)->p_W, kCam, m.options().view, {}));
  ASSERT_FALSE(mem::in_view(m.primitive(side)->p_W, kCam, m.options().view, {}));
  for (int k = 0; k < m.options().forget_after_misses - 1; ++k) {
    const auto rk = m.update(frame(20.0 + k, kCam, {}));
    EXPECT_EQ(rk.forgotten, 0);
  }
  EXPECT_EQ(m.primitive(top)->misses, m.options().forget_after_misses - 1);
  const auto last = m.update(frame(30.0, kCam, {}));
  EXPECT_EQ(last.forgotten, 1);
  EXPECT_EQ(m.primitive(top), nullptr);
  EXPECT_NE(m.primitive(side), nullptr);
}

TEST(Memory, AnOccludedSurfaceIsNotForgotten) {
  mem::AffordanceMemory m;
  const auto r = m.update(frame(1.0, kCam, {table(0, {-0.3, -0.3}, {0.3, 0.3}, 0.7, kCam)}));
  // A board held between the camera and the table, facing the camera, 0.75 m from it.
  const Eigen::Vector3d o = kCam.translation();
  const Eigen::Vector3d towards = (Eigen::Vector3d(0, 0, 0.7) - o).normalized();
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), -towards).matrix();
  X_WB.translation() = o + 0.75 * towards;
  const auto board = plane(1, X_WB, {1.2, 1.2}, kCam);
  const auto* entry = m.primitive(r.primitive_ids.at(0));
  EXPECT_TRUE(mem::in_view(entry->p_W, kCam, m.options().view, {}));
  EXPECT_FALSE(mem::in_view(entry->p_W, kCam, m.options().view, {per::expressed_in(board, kCam)}));
  for (int k = 0; k < 5; ++k) m.update(frame(2.0 + k, kCam, {board}));
  EXPECT_NE(m.primitive(r.primitive_ids.at(0)), nullptr) << "hidden, not gone";
  EXPECT_EQ(m.primitive(r.primitive_ids.at(0))->misses, 0);
}

TEST(Memory, VerificationStatesOutliveReperceptionAndRejectedAreNotProposed) {
  mem::AffordanceMemory m;
  const auto top = [&](int id, double z) { return table(id, {-0.5, -0.5}, {0.5, 0.5}, z, kCam); };
  m.update(frame(1.0, kCam, {top(7, 0.7), top(8, 0.3)},
                 {hypothesis(3, 7, "support"), hypothesis(4, 8, "lean")}));
  ASSERT_EQ(m.hypotheses().size(), 2u);
  const uint32_t support = m.hypotheses()[0].id, lean = m.hypotheses()[1].id;
  EXPECT_TRUE(m.apply({lean, mem::Verification::rejected, "gives way", 1.2, 0.05, 5.0, {}}));
  EXPECT_TRUE(m.apply({support, mem::Verification::verified, "resists", 22.0, 0.001, 6.0, {}}));
  EXPECT_FALSE(m.apply({999, mem::Verification::verified, "resists", 22.0, 0.001, 6.0, {}}));
  // An aborted try decides nothing.
  EXPECT_TRUE(m.apply({support, mem::Verification::unverified, "wrench stale", 0, 0, 7.0, {}}));
  EXPECT_EQ(m.hypothesis(support)->state, mem::Verification::verified);
  EXPECT_EQ(m.hypothesis(support)->tries, 2);
  // A re-perception of both surfaces (new frame ids) keeps their hypotheses' ids and states.
  m.update(frame(8.0, kCam, {top(0, 0.705), top(1, 0.298)},
                 {hypothesis(0, 1, "lean"), hypothesis(1, 0, "support")}));
  ASSERT_EQ(m.hypotheses().size(), 2u);
  EXPECT_EQ(m.hypothesis(lean)->state, mem::Verification::rejected);
  EXPECT_EQ(m.hypothesis(lean)->observations, 2);
  EXPECT_EQ(m.hypothesis(support)->state, mem::Verification::verified);
  const auto proposed = m.proposals(Eigen::Isometry3d::Identity());
  ASSERT_EQ(proposed.size(), 1u) << "the rejected lean is not proposed again";
  EXPECT_EQ(proposed[0].id, static_cast<int>(support));
  mem::Query q;
  q.affordance = "lean";
  EXPECT_EQ(m.query(q).size(), 1u);
  q = {};
  q.state = mem::Verification::verified;
  EXPECT_EQ(m.query(q).size(), 1u);
  q = {};
  q.end_effector = "left_hand";
  EXPECT_EQ(m.query(q).size(), 0u);
  q = {};
  q.reachable = true;
  EXPECT_EQ(m.query(q).size(), 2u);
}

TEST(Memory, ProposalsAreExpressedInTheStanceAskedFor) {
  mem::AffordanceMemory m;
  auto h = hypothesis(0, 0, "support");
  h.tsr.X_SW.translation() = Eigen::Vector3d(0.5, 0, 0.7);  // the table's frame
  h.best.push_back({h.tsr.X_SW, 0.6, 0});
  m.update(frame(1.0, kCam, {table(0, {0.2, -0.3}, {0.8, 0.3}, 0.7, kCam)}, {h}));
  // The robot stepped 0.2 m forward and turned 90 deg left.
  Eigen::Isometry3d X_WS2 = Eigen::Isometry3d::Identity();
  X_WS2.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).matrix();
  X_WS2.translation() = Eigen::Vector3d(0.2, 0, 0);
  const auto p = m.proposals(X_WS2);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_TRUE(p[0].tsr.X_SW.translation().isApprox(Eigen::Vector3d(0, -0.3, 0.7), 1e-9))
      << p[0].tsr.X_SW.translation().transpose();
  EXPECT_TRUE(p[0].best[0].X_SE.translation().isApprox(Eigen::Vector3d(0, -0.3, 0.7), 1e-9));
}

// A rail first seen in two pieces too far apart to be one (two entries), its hold verified on the
// second; a view of it whole joins them: one entry, the older id, the verified hold kept by its id.
TEST(Memory, EntriesThatAViewJoinsBecomeOne) {
  mem::AffordanceMemory m;
  const auto gap = mem::MemoryOptions{}.overlap_gap_m;
  const auto r1 = m.update(
      frame(1.0, kCam, {rail(0, -0.6, -0.2, 0.0, 1.0, 0.02, kCam)}, {hypothesis(0, 0, "hold")}));
  const auto r2 = m.update(frame(2.0, kCam, {rail(0, -0.2 + 2 * gap, 0.6, 0.0, 1.0, 0.02, kCam)},
                                 {hypothesis(0, 0, "hold")}));
  ASSERT_EQ(m.primitives().size(), 2u) << "the pieces stay apart";
  const uint32_t older = r1.primitive_ids.at(0), younger = r2.primitive_ids.at(0);
  uint32_t held = 0;
  for (const auto& h : m.hypotheses())
    if (h.primitive_id == younger) held = h.id;
  mem::VerificationRecord v{held, mem::Verification::verified, "resists", 20.1, 0.0007, 2.0, {}};
  ASSERT_TRUE(m.apply(v));
  const auto r3 = m.update(
      frame(3.0, kCam, {rail(0, -0.6, 0.6, 0.0, 1.0, 0.02, kCam)}, {hypothesis(0, 0, "hold")}));
  EXPECT_EQ(r3.merged, 1);
  ASSERT_EQ(m.primitives().size(), 1u);
  EXPECT_EQ(m.primitives()[0].id, older) << "the older id stays";
  EXPECT_NEAR(m.primitives()[0].p_W.length_m, 1.2, 0.01);
  EXPECT_EQ(m.primitives()[0].observations, 3);
  EXPECT_EQ(r3.primitive_ids.at(0), older);
  ASSERT_EQ(m.hypotheses().size(), 1u) << "one hold of the right hand on the one rail";
  EXPECT_EQ(m.hypotheses()[0].id, held) << "the verified one, by the id its result named";
  EXPECT_EQ(m.hypotheses()[0].state, mem::Verification::verified);
  EXPECT_EQ(m.hypotheses()[0].primitive_id, older);
}

// A tread seen whole, then half at the last glance: the hypothesis the last view made has the
// half's region, the proposal the whole tread's (the fused surface), outline and all.
TEST(Memory, ProposalsCoverTheSurfaceAsFusedOverTheViews) {
  mem::AffordanceMemory m;
  const auto support = [](const per::Primitive& p_C) {
    auto h = hypothesis(0, 0, "support");
    const auto p_S = per::expressed_in(p_C, kCam);
    h.tsr.X_SW = p_S.X_SP;
    h.tsr.bounds << -0.5 * p_S.extent_m.x(), 0.5 * p_S.extent_m.x(), -0.5 * p_S.extent_m.y(),
        0.5 * p_S.extent_m.y(), 0, 0, 0, 0, 0, 0, -3.14, 3.14;
    h.outline_W = p_S.hull_P;
    return h;
  };
  const auto whole = table(0, {0.5, -0.5}, {0.78, 0.5}, 0.17, kCam);
  const auto half = table(0, {0.5, -0.5}, {0.78, 0.0}, 0.17, kCam);
  m.update(frame(1.0, kCam, {whole}, {support(whole)}));
  m.update(frame(2.0, kCam, {half}, {support(half)}));
  ASSERT_EQ(m.hypotheses().size(), 1u);
  EXPECT_NEAR(m.hypotheses()[0].h_S.tsr.bounds(0, 1), 0.25, 1e-6) << "the last view's half";
  const auto p = m.proposals(Eigen::Isometry3d::Identity());
  ASSERT_EQ(p.size(), 1u);
  const auto& b = p[0].tsr.bounds;
  EXPECT_NEAR(b(0, 1) - b(0, 0), 1.0, 1e-6) << "the whole tread's length";
  EXPECT_NEAR(b(1, 1) - b(1, 0), 0.28, 1e-6);
  EXPECT_NEAR(p[0].tsr.X_SW.translation().y(), 0.0, 1e-6);
  double lo = 1, hi = -1;
  for (const auto& q : p[0].outline_W) {
    lo = std::min(lo, q.x());
    hi = std::max(hi, q.x());
  }
  EXPECT_NEAR(hi - lo, 1.0, 1e-6) << "the outline, too";
  EXPECT_EQ(b(5, 1), 3.14) << "the rule's free rotation stays";
}

// A bar fitted twice as thick once (seen under load: r 0.041 for a 0.02 rail), its axis inside the
// rail: one bar. A bar as thick 4.5 cm beside the rail (outside it) stays a bar of its own.
TEST(Memory, ABarFittedTooThickOnceJoinsTheBarItLiesIn) {
  mem::AffordanceMemory m;
  const auto r1 = m.update(frame(1.0, kCam, {rail(0, -0.5, 0.5, 0.0, 1.0, 0.02, kCam)}));
  m.update(frame(2.0, kCam, {rail(0, -0.5, 0.5, 0.0, 1.0, 0.02, kCam)}));
  const auto r3 = m.update(frame(3.0, kCam, {rail(0, -0.4, 0.5, 0.01, 1.0, 0.041, kCam)}));
  EXPECT_EQ(r3.fused, 1);
  EXPECT_EQ(r3.primitive_ids.at(0), r1.primitive_ids.at(0));
  ASSERT_EQ(m.primitives().size(), 1u);
  EXPECT_NEAR(m.primitives()[0].p_W.radius_m, (2 * 0.02 + 0.041) / 3, 1e-9) << "outvoted";
  mem::AffordanceMemory control;
  control.update(frame(1.0, kCam, {rail(0, -0.5, 0.5, 0.0, 1.0, 0.02, kCam)}));
  const auto c2 = control.update(frame(2.0, kCam, {rail(0, -0.4, 0.5, 0.045, 1.0, 0.041, kCam)}));
  EXPECT_EQ(c2.added, 1) << "beside the rail, not in it";
}

TEST(Memory, AVerifiedRegionIsNarrowedToWhereTheHandTouched) {
  mem::AffordanceMemory m;
  auto h = hypothesis(0, 0, "lean");
  h.tsr.X_SW.translation() = Eigen::Vector3d(0, 0, 0.7);  // the table top's frame
  h.tsr.bounds << -0.5, 0.5, -0.4, 0.4, 0, 0, 0, 0, 0, 0, -3.14, 3.14;
  m.update(frame(1.0, kCam, {table(0, {-0.5, -0.4}, {0.5, 0.4}, 0.7, kCam)}, {h}));
  const uint32_t id = m.hypotheses()[0].id;
  mem::VerificationRecord v{id, mem::Verification::verified, "resists", 21.0, 0.001, 2.0, {}};
  v.p_W_contact = Eigen::Vector3d(0.45, -0.1, 0.7);  // near the region's +x edge
  ASSERT_TRUE(m.apply(v));
  const auto p = m.proposals(Eigen::Isometry3d::Identity());
  ASSERT_EQ(p.size(), 1u);
  const auto& b = p[0].tsr.bounds;
  EXPECT_NEAR(b(0, 0), 0.35, 1e-9);
  EXPECT_NEAR(b(0, 1), 0.5, 1e-9) << "within the region";
  EXPECT_NEAR(b(1, 0), -0.2, 1e-9);
  EXPECT_NEAR(b(1, 1), 0.0, 1e-9);
  EXPECT_EQ(b(5, 1), 3.14) << "the rotations stay";
  EXPECT_EQ(p[0].verification, "verified");
  // The belief keeps the whole region as perceived.
  EXPECT_EQ(m.hypothesis(id)->h_S.tsr.bounds(0, 0), -0.5);
}

TEST(Memory, AVerifiedHoldIsNarrowedAlongTheBar) {
  mem::AffordanceMemory m;
  auto h = hypothesis(0, 0, "hold");
  // The bar's region: along its axis (W's z is the rail's x), wrapped around it.
  h.tsr.X_SW.linear() << Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
      Eigen::Vector3d::UnitX();
  h.tsr.X_SW.translation() = Eigen::Vector3d(0.4, -0.3, 1.0);
  h.tsr.bounds << 0, 0, 0, 0, -0.4, 0.4, 0, 0, 0, 0, -3.14, 3.14;
  m.update(frame(1.0, kCam, {rail(0, 0.0, 0.8, -0.3, 1.0, 0.02, kCam)}, {h}));
  const uint32_t id = m.hypotheses()[0].id;
  mem::VerificationRecord v{id, mem::Verification::verified, "resists", 20.5, 0.0007, 2.0, {}};
  v.p_W_contact = Eigen::Vector3d(0.6, -0.3, 1.03);  // on top of the bar, 0.2 m along it
  ASSERT_TRUE(m.apply(v));
  const auto p = m.proposals(Eigen::Isometry3d::Identity());
  ASSERT_EQ(p.size(), 1u);
  const auto& b = p[0].tsr.bounds;
  EXPECT_NEAR(b(2, 0), 0.1, 1e-9);
  EXPECT_NEAR(b(2, 1), 0.3, 1e-9);
  EXPECT_TRUE((b.topLeftCorner<2, 2>().isZero())) << "on the axis still";
  EXPECT_EQ(b(5, 0), -3.14) << "around it still";
}

TEST(Memory, BadInputIsRefusedAndLeavesTheMemoryAsItWas) {
  mem::AffordanceMemory m;
  m.update(frame(1.0, kCam, {table(0, {-0.3, -0.3}, {0.3, 0.3}, 0.7, kCam)}));
  auto bad = table(1, {-0.3, -0.3}, {0.3, 0.3}, 0.7, kCam);
  bad.normal_S.x() = std::nan("");
  afford::testing::expect_throw_with<std::invalid_argument>(
      [&] { m.update(frame(2.0, kCam, {bad})); }, {"primitive 1", "not finite"});
  auto nan_pose = kCam;
  nan_pose.translation().x() = std::nan("");
  afford::testing::expect_throw_with<std::invalid_argument>(
      [&] { m.update(frame(2.0, nan_pose, {})); }, {"X_WS, X_SC"});
  afford::testing::expect_throw_with<std::invalid_argument>(
      [&] {
        m.update(frame(2.0, kCam, {table(0, {-0.3, -0.3}, {0.3, 0.3}, 0.7, kCam)},
                       {hypothesis(0, 5, "support")}));
      },
      {"hypothesis 0", "primitive 5"});
  ASSERT_EQ(m.primitives().size(), 1u);
  EXPECT_EQ(m.primitives()[0].observations, 1) << "nothing of the refused frames was fused";
  EXPECT_EQ(m.updates(), 1u);
  afford::testing::expect_throw_with<std::invalid_argument>(
      [] { mem::verification_from_string("maybe"); }, {"'maybe'", "verified"});
  afford::testing::expect_throw_with<std::invalid_argument>(
      [] {
        mem::MemoryOptions o;
        o.fusion_window = 0;
        mem::AffordanceMemory bad_options(o);
      },
      {"fusion_window"});
}

}  // namespace
