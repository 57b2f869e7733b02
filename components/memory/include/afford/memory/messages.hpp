#pragma once
// The memory as IDL messages (afford/msg/memory.idl) and a frame from afford-perception's and
// afford-affordances' messages; for processes and tools only.
#include <afford/msg/affordances.h>
#include <afford/msg/memory.h>
#include <afford/msg/perception.h>
#include <afford/msg/verification.h>
#include <afford/memory/memory.hpp>

namespace afford::memory {

/// The frame of a Primitives message and the AffordanceHypotheses made from it (hypotheses may be
/// null: primitives only). Throws std::invalid_argument when the primitives carry no robot pose
/// (the memory is in the world: it needs where the sensor was) or are malformed.
Frame frame_from_msgs(const msg::Primitives& primitives,
                      const msg::AffordanceHypotheses* hypotheses);

/// A VerificationResult as a record ("aborted": unverified, decides nothing). Throws
/// std::invalid_argument for an unknown decision.
VerificationRecord record_from_msg(const msg::VerificationResult& m);

msg::MemoryPrimitive to_msg(const PrimitiveEntry& e);
msg::MemoryHypothesis to_msg(const HypothesisEntry& e);
/// The memory's surfaces as a Primitives message of a frame: in that frame's cloud frame C (from
/// its X_WS and X_SC), ids the memory's (those its proposals name), with the frame's header, up
/// and robot pose: the scene to plan in for whoever reads the proposals (afford-planner,
/// afford-verify: their primitives_topic).
msg::Primitives surfaces_msg(const AffordanceMemory& m, const msg::Primitives& frame,
                             const Frame& f);

/// The whole belief; header: frame "world", the last fused cloud's stamp, seq = updates.
msg::Belief belief_msg(const AffordanceMemory& m, int64_t last_stamp_ns, uint64_t results,
                       double update_ms);

/// A query's fields; throws std::invalid_argument naming a bad `reachable` or `verification`.
Query query_from_msg(const msg::MemoryQueryRequest& m);

}  // namespace afford::memory
