#pragma once
// Hypotheses as the IDL message (afford/msg/affordances.idl); for processes and tools only.
#include <vector>

#include <afford/msg/affordances.h>
#include <afford/affordances/hypotheses.hpp>

namespace afford::affordances {

msg::TaskSpaceRegion to_msg(const Tsr& tsr);
/// Throws std::invalid_argument for bounds with min > max or NaN.
Tsr from_msg(const msg::TaskSpaceRegion& m);

msg::AffordanceHypotheses to_msg(const std::vector<Hypothesis>& hs, const msg::Header& source,
                                 const Eigen::Isometry3d& X_SC, double processing_ms);

}  // namespace afford::affordances
