#include <afford/planner/goals.hpp>

#include <algorithm>
#include <cstdlib>

#include <fmt/format.h>

namespace afford::planner {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  for (size_t a = 0; a <= s.size();) {
    const size_t b = std::min(s.find(sep, a), s.size());
    out.push_back(s.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

double to_number(const std::string& s, const std::string& goal) {
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (s.empty() || !end || *end != '\0')
    throw std::invalid_argument(fmt::format("goal '{}': '{}' is not a number", goal, s));
  return x;
}

// A term's filter: z=MIN..MAX (the TSR centre's height, m) or "verified" (by touch, afford-memory).
void parse_filter(const std::string& f, const std::string& goal, const std::string& term, Term& x) {
  if (f == "verified") {
    x.verified_only = true;
    return;
  }
  const auto dots = f.find("..");
  if (f.rfind("z=", 0) != 0 || dots == std::string::npos)
    throw std::invalid_argument(fmt::format(
        "goal '{}': term '{}': '{}': a filter is z=MIN..MAX (m) or verified", goal, term, f));
  x.z_min = to_number(f.substr(2, dots - 2), goal);
  x.z_max = to_number(f.substr(dots + 2), goal);
  if (!(x.z_min <= x.z_max))
    throw std::invalid_argument(fmt::format("goal '{}': z MIN > MAX", goal));
}

}  // namespace

Goal parse_goal(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument(
        fmt::format("goal '{}': give NAME=AFFORDANCE:END_EFFECTOR[+...]", text));
  Goal g;
  g.name = text.substr(0, eq);
  for (const auto& t : split(text.substr(eq + 1), '+')) {
    const auto parts = split(t, ':');
    if (parts.size() < 2 || parts.size() > 4 || parts[0].empty() || parts[1].empty())
      throw std::invalid_argument(fmt::format(
          "goal '{}': term '{}': give AFFORDANCE:END_EFFECTOR[:z=MIN..MAX][:verified]", text, t));
    Term x{parts[0], parts[1]};
    for (size_t i = 2; i < parts.size(); ++i) parse_filter(parts[i], text, t, x);
    g.terms.push_back(x);
  }
  return g;
}

std::optional<std::vector<const affordances::Hypothesis*>> choose(
    const Goal& goal, const std::vector<affordances::Hypothesis>& hs, std::string* why) {
  std::vector<const affordances::Hypothesis*> out;
  for (const auto& t : goal.terms) {
    // The most stable of the matching hypotheses in H_R (Eq. 6): one outside it is not stably
    // reachable by the maps, and the IK would be asked for what they already refused.
    const affordances::Hypothesis* best = nullptr;
    int matching = 0, usable = 0;
    for (const auto& h : hs) {
      const double z = h.tsr.X_SW.translation().z();
      if (h.affordance != t.affordance || h.end_effector != t.end_effector || z < t.z_min ||
          z > t.z_max)
        continue;
      if (std::find(out.begin(), out.end(), &h) != out.end()) continue;
      ++matching;
      if (t.verified_only && h.verification != "verified") continue;
      ++usable;
      if (h.reachable && (!best || h.best_stability > best->best_stability)) best = &h;
    }
    if (!best) {
      if (why)
        *why = matching == 0
                   ? fmt::format("no {} hypothesis of {} matches", t.affordance, t.end_effector)
               : usable == 0
                   ? fmt::format("{} {} hypotheses of {} match, none is verified by touch",
                                 matching, t.affordance, t.end_effector)
                   : fmt::format("{} {} hypotheses of {} match, none is reachable (Eq. 6)", usable,
                                 t.affordance, t.end_effector);
      return std::nullopt;
    }
    out.push_back(best);
  }
  return out;
}

}  // namespace afford::planner
