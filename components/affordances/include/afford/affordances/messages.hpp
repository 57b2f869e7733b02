#pragma once
// Hypotheses as the IDL message (afford/msg/affordances.idl); for processes and tools only.
#include <vector>

#include <afford/msg/affordances.h>
#include <afford/affordances/hypotheses.hpp>

namespace afford::affordances {

msg::AffordanceHypotheses to_msg(const std::vector<Hypothesis>& hs, const msg::Header& source,
                                 const Eigen::Isometry3d& X_SC, double processing_ms);

}  // namespace afford::affordances
