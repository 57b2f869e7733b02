#pragma once
// The project's messages in Foxglove's 3D schemas (JSON encoding, schema encoding jsonschema), so
// that Foxglove's and Lichtblick's 3D panel draws them with no plugin: the viewer offers each as a
// derived channel beside the message's own (docs/viewer.md).
#include <string>

#include <afford/msg/affordances.h>
#include <afford/msg/perception.h>

namespace afford::viewer {

/// A Foxglove schema: its name (the 3D panel picks channels by it), its text, and the encodings of
/// the schema and of the messages (JSON Schema and JSON here; OMG IDL and CDR: foxglove_cdr.hpp).
struct FoxgloveSchema {
  std::string name;
  std::string text;
  std::string encoding = "json";
  std::string schema_encoding = "jsonschema";
};

/// foxglove.SceneUpdate, with the members scene_update_json writes.
const FoxgloveSchema& scene_update_schema();

/// The primitives of one frame as a foxglove.SceneUpdate in the cloud's frame (header.frame_id):
/// a plane as its hull's outline (a line loop in the plane's frame P), a cylinder as a cylinder
/// (size 2r, 2r, length along P's z). One entity per primitive, `primitive-<id>`; the entities of
/// the previous frame are replaced (a deletion of all first). Colours by what the surface affords
/// (kSupportColor: facing up, kLeanColor: vertical, kGraspColor: cylinders, kOtherColor).
std::string scene_update_json(const msg::Primitives& primitives);

/// The reachable hypotheses of one frame as a foxglove.SceneUpdate in the stance frame: each best
/// end-effector pose X_SE as an arrow down the TCP's z onto the TCP (where the palm or sole
/// presses), in its affordance's colour, entity `hypothesis-<id>` with the
/// affordance, end effector and stability as metadata.
std::string scene_update_json(const msg::AffordanceHypotheses& hypotheses);

}  // namespace afford::viewer
