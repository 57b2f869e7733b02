// The planner's goals: parsing, and the choice of hypotheses from H_R only (issue 17: Fig. 10's
// foot goal must not fall back to a support outside the maps' reach).
#include <gtest/gtest.h>

#include <afford/planner/goals.hpp>

namespace {

namespace pl = afford::planner;
using afford::affordances::Hypothesis;

Hypothesis hypothesis(int id, const std::string& affordance, const std::string& eef, double z,
                      bool reachable, double stability) {
  Hypothesis h;
  h.id = id;
  h.affordance = affordance;
  h.end_effector = eef;
  h.tsr.X_SW.translation().z() = z;
  h.reachable = reachable;
  h.best_stability = stability;
  return h;
}

TEST(PlannerGoals, ChoosesTheMostStableReachableHypothesis) {
  const auto g = pl::parse_goal("step=hold:right_hand+support:right_foot:z=0.1..0.3");
  ASSERT_EQ(g.terms.size(), 2u);
  EXPECT_EQ(g.terms[1].z_min, 0.1);
  const std::vector<Hypothesis> hs = {
      hypothesis(0, "hold", "right_hand", 1.1, true, 0.5),
      hypothesis(1, "support", "right_foot", 0.17, false, 0.9),  // the most stable, not in H_R
      hypothesis(2, "support", "right_foot", 0.17, true, 0.3),
      hypothesis(3, "support", "right_foot", 0.0, true, 0.95),  // the floor: outside z
  };
  std::string why;
  const auto c = pl::choose(g, hs, &why);
  ASSERT_TRUE(c) << why;
  EXPECT_EQ((*c)[0]->id, 0);
  EXPECT_EQ((*c)[1]->id, 2);
  // Only hypotheses outside H_R: none, and why.
  const std::vector<Hypothesis> out = {hs[0], hs[1]};
  EXPECT_FALSE(pl::choose(g, out, &why));
  EXPECT_NE(why.find("none is reachable"), std::string::npos) << why;
  EXPECT_FALSE(pl::choose(pl::parse_goal("x=lean:left_hand"), hs, &why));
  EXPECT_NE(why.find("no lean hypothesis of left_hand matches"), std::string::npos) << why;
  EXPECT_THROW(pl::parse_goal("x=hold"), std::invalid_argument);
  EXPECT_THROW(pl::parse_goal("x=hold:right_hand:z=1..0"), std::invalid_argument);
}

// Issue 18, point 3: a goal can require hypotheses verified by touch (afford-memory's state).
TEST(PlannerGoals, AVerifiedTermTakesOnlyVerifiedHypotheses) {
  const auto g = pl::parse_goal("lean=lean:right_hand:verified");
  ASSERT_EQ(g.terms.size(), 1u);
  EXPECT_TRUE(g.terms[0].verified_only);
  EXPECT_TRUE(pl::parse_goal("s=support:right_foot:z=0.1..0.3:verified").terms[0].verified_only);
  std::vector<Hypothesis> hs = {hypothesis(0, "lean", "right_hand", 1.0, true, 0.9),
                                hypothesis(1, "lean", "right_hand", 1.0, true, 0.4)};
  hs[0].verification = "unverified";  // the more stable one, not tried yet
  hs[1].verification = "verified";
  std::string why;
  const auto c = pl::choose(g, hs, &why);
  ASSERT_TRUE(c) << why;
  EXPECT_EQ((*c)[0]->id, 1);
  EXPECT_EQ((*pl::choose(pl::parse_goal("lean=lean:right_hand"), hs))[0]->id, 0);
  hs[1].verification = "unverified";
  EXPECT_FALSE(pl::choose(g, hs, &why));
  EXPECT_NE(why.find("none is verified by touch"), std::string::npos) << why;
  EXPECT_THROW(pl::parse_goal("x=lean:right_hand:checked"), std::invalid_argument);
}

}  // namespace
