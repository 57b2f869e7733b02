// A slow client's queue drops an older frame of a stream that has a newer one waiting before it
// drops anything else: the one IK reply or result beside a stream of clouds gets through.
#include <afford/viewer/ws_server.hpp>

#include <gtest/gtest.h>

namespace {

using afford::viewer::frame_to_drop;
using Streams = std::vector<std::optional<uint32_t>>;
constexpr uint32_t kClouds = 1, kIkReply = 2;

TEST(SendQueue, AnOlderCloudGoesBeforeTheLoneIkReply) {
  // ik reply, cloud, cloud: the first cloud goes, not the older reply.
  EXPECT_EQ(frame_to_drop(Streams{kIkReply, kClouds, kClouds}, 0), 1u);
}

TEST(SendQueue, WithOneFrameOfEachStreamTheOldestGoes) {
  EXPECT_EQ(frame_to_drop(Streams{kIkReply, kClouds}, 0), 0u);
  // ... unless only superseded frames may go (a big queue within its bounds).
  EXPECT_EQ(frame_to_drop(Streams{kIkReply, kClouds}, 0, true), std::nullopt);
  EXPECT_EQ(frame_to_drop(Streams{kIkReply, kClouds, kClouds}, 0, true), 1u);
}

TEST(SendQueue, NeverTheFrameBeingWrittenNorAControlMessage) {
  // frame 0 is on the wire; a control message (no stream) stays.
  EXPECT_EQ(frame_to_drop(Streams{kClouds, std::nullopt, kClouds}, 1), 2u);
  EXPECT_EQ(frame_to_drop(Streams{std::nullopt, std::nullopt}, 0), std::nullopt);
  EXPECT_EQ(frame_to_drop(Streams{kClouds}, 1), std::nullopt);
}

}  // namespace
