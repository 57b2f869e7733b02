#pragma once
// Hypotheses as the IDL message (afford/msg/affordances.idl); for processes and tools only.
#include <vector>

#include <afford/msg/affordances.h>
#include <afford/affordances/hypotheses.hpp>

namespace afford::affordances {

msg::TaskSpaceRegion to_msg(const Tsr& tsr);
/// Throws std::invalid_argument for bounds with min > max or NaN.
Tsr from_msg(const msg::TaskSpaceRegion& m);

/// A hypothesis from its message (best poses with their qualities; the surface point indices are
/// not in the message: -1). Throws std::invalid_argument for a malformed TSR.
Hypothesis from_msg(const msg::AffordanceHypothesis& m);

msg::AffordanceHypothesis to_msg(const Hypothesis& h);

msg::AffordanceHypotheses to_msg(const std::vector<Hypothesis>& hs, const msg::Header& source,
                                 const Eigen::Isometry3d& X_SC, double processing_ms);

}  // namespace afford::affordances
