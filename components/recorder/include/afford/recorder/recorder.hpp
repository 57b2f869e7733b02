#pragma once
// The recorder's logic (issue 20), without DDS: samples offered from any thread (DDS callbacks)
// go through a bounded queue to one writing thread and into an MCAP file. offer() never blocks: a
// full queue drops the sample and counts it, so memory stays bounded whatever the rate. A failed
// write (a full disk) stops the recording with its reason; the file keeps every chunk written.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <afford/mcap/mcap.hpp>

namespace afford::recorder {

/// A topic to record: its channel's topic, its type's name and self-contained IDL (the schema),
/// and metadata (the writer's QoS).
struct TopicSpec {
  std::string topic;
  std::string type;
  std::string idl;
  std::map<std::string, std::string> metadata;
};

struct RecorderOptions {
  std::string path;
  size_t max_queue_bytes = size_t{512} << 20;  ///< samples waiting for the disk, at most
  uint64_t max_file_bytes = 0;                 ///< stop at this size (0: no limit)
  /// A chunk is written once its first message is this old (s), however small: what a crash
  /// (SIGKILL, power loss) loses is bounded in time as well as in bytes.
  double max_chunk_age_s = 1.0;
  mcap::WriterOptions writer;
};

struct TopicCounts {
  std::string topic;
  uint64_t received = 0;  ///< offered
  uint64_t written = 0;   ///< in the file
  uint64_t dropped = 0;   ///< the queue was full (or the recording had stopped)
};

class Recorder {
 public:
  /// Creates the file and starts the writing thread; throws mcap::McapError.
  explicit Recorder(RecorderOptions options);
  ~Recorder();  ///< stop()
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// A channel for a topic (one schema per type); thread-safe. Returns its handle for offer().
  int add_topic(const TopicSpec& spec);
  /// Queues a sample (its bytes are copied) or drops it; never blocks on the disk. Its sequence
  /// number is the channel's count of samples offered, so gaps in the file are drops.
  void offer(int channel, const uint8_t* data, size_t size, uint64_t publish_time_ns,
             uint64_t log_time_ns);
  /// Writes what is queued and closes the file (summary and index). Idempotent.
  void stop();

  /// Why the recording stopped by itself: a write error (a full disk) or the size limit.
  std::optional<std::string> stopped_because() const;
  std::vector<TopicCounts> counts() const;
  uint64_t bytes_written() const;

 private:
  struct Queued {
    int channel;
    mcap::Message message;
  };
  void run();
  void write_batch(std::deque<Queued>& batch);
  void flush_old_chunk();

  RecorderOptions options_;
  // Lock order: writer_mutex_, then mutex_. offer() takes mutex_ alone, never the disk's lock.
  std::mutex writer_mutex_;  // writer_
  mcap::Writer writer_;
  mutable std::mutex mutex_;  // the queue, the counts, the channels, the flags
  std::condition_variable wake_;
  std::deque<Queued> queue_;
  size_t queued_bytes_ = 0;
  bool stopping_ = false;
  std::atomic<bool> accepting_{true};
  std::optional<std::string> stopped_because_;
  std::map<std::string, uint16_t> schema_of_type_;
  std::vector<uint16_t> channel_ids_;
  std::vector<TopicCounts> counts_;
  std::atomic<uint64_t> bytes_written_{0};
  std::thread thread_;  // last: started once everything above exists
};

}  // namespace afford::recorder
