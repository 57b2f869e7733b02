#pragma once
// The QoS profiles of the project (docs/topics.md). Plain data: no Fast DDS types here.
#include <cstdint>

namespace afford {

struct Qos {
  enum class Reliability { best_effort, reliable };
  enum class Durability { volatile_, transient_local };
  enum class History { keep_last, keep_all };

  Reliability reliability = Reliability::best_effort;
  Durability durability = Durability::volatile_;
  History history = History::keep_last;
  int32_t depth = 5;           ///< samples kept per instance with keep_last
  int32_t max_samples = 1000;  ///< bound on samples kept with keep_all (writer and reader)
  /// > 0: the writer must publish at least this often (MANUAL_BY_TOPIC liveliness), or its
  /// readers report it not alive; readers with a lease only match writers with a shorter one.
  double liveliness_lease_s = 0;
  bool data_sharing = false;  ///< Fast DDS zero-copy data-sharing (bounded types only)

  /// Sensor streams (camera, IMU, wrench): newest data matters, old data is useless.
  static Qos sensor(int32_t depth = 5) {
    Qos q;
    q.depth = depth;
    return q;
  }
  /// State (robot state, parameters, maps' status): reliable, and a late joiner gets the last value
  /// of every instance.
  static Qos state(int32_t depth = 1) {
    Qos q;
    q.reliability = Reliability::reliable;
    q.durability = Durability::transient_local;
    q.depth = depth;
    return q;
  }
  /// Commands and events: reliable, nothing dropped while fewer than `bound` are pending.
  static Qos events(int32_t bound = 1000) {
    Qos q;
    q.reliability = Reliability::reliable;
    q.history = History::keep_all;
    q.max_samples = bound;
    return q;
  }
  /// Reliable keep-last stream: a sensor stream that must not lose samples (benchmarks, logging).
  static Qos reliable_stream(int32_t depth = 8) {
    Qos q;
    q.reliability = Reliability::reliable;
    q.depth = depth;
    return q;
  }
};

}  // namespace afford
