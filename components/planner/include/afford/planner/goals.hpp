#pragma once
// Goals of the planner: which hypotheses to use together in one whole-body configuration (Fig. 10:
// "hold the handrail with the right hand", "... and support the right foot on the first step").
// A goal is text: NAME=TERM+TERM..., a term AFFORDANCE:END_EFFECTOR[:z=MIN..MAX][:verified] (the
// TSR centre's height in the stance frame, m; only hypotheses verified by touch, which
// afford-memory marks: issue 18). For each term the most stable hypothesis of H_R (Eq. 6) that
// matches is chosen; a term whose matching hypotheses are all outside H_R has none. No DDS.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <afford/affordances/hypotheses.hpp>

namespace afford::planner {

struct Term {
  std::string affordance, end_effector;
  double z_min = -1e9, z_max = 1e9;  ///< m, stance frame
  bool verified_only = false;        ///< only hypotheses whose verification is "verified"
};

struct Goal {
  std::string name;
  std::vector<Term> terms;
};

/// Throws std::invalid_argument naming what is wrong in `text`.
Goal parse_goal(const std::string& text);

/// The hypotheses of a goal, one per term (distinct), or nullopt with `why` when a term has none.
std::optional<std::vector<const affordances::Hypothesis*>> choose(
    const Goal& goal, const std::vector<affordances::Hypothesis>& hs, std::string* why = nullptr);

}  // namespace afford::planner
