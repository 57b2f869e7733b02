// The recorder (recorder.hpp): a bounded queue to one writing thread.
#include <afford/recorder/recorder.hpp>

#include <chrono>

#include <fmt/format.h>

namespace afford::recorder {

Recorder::Recorder(RecorderOptions options)
    : options_(std::move(options)),
      writer_(options_.path, options_.writer),
      thread_([this] { run(); }) {}

Recorder::~Recorder() {
  try {
    stop();
  } catch (const mcap::McapError&) {
    // stop() called explicitly reports it; a destructor must not throw.
  }
}

int Recorder::add_topic(const TopicSpec& spec) {
  std::lock_guard writing(writer_mutex_);
  std::lock_guard lock(mutex_);
  auto schema = schema_of_type_.find(spec.type);
  if (schema == schema_of_type_.end())
    schema =
        schema_of_type_.emplace(spec.type, writer_.add_schema(spec.type, "omgidl", spec.idl)).first;
  channel_ids_.push_back(writer_.add_channel(schema->second, spec.topic, "cdr", spec.metadata));
  counts_.push_back({spec.topic, 0, 0, 0});
  return static_cast<int>(channel_ids_.size()) - 1;
}

void Recorder::offer(int channel, const uint8_t* data, size_t size, uint64_t publish_time_ns,
                     uint64_t log_time_ns) {
  std::lock_guard lock(mutex_);
  TopicCounts& c = counts_.at(static_cast<size_t>(channel));
  const auto sequence = static_cast<uint32_t>(c.received++);
  if (!accepting_ || queued_bytes_ + size > options_.max_queue_bytes) {
    ++c.dropped;
    return;
  }
  mcap::Message m{channel_ids_[static_cast<size_t>(channel)], sequence, log_time_ns,
                  publish_time_ns, std::string(reinterpret_cast<const char*>(data), size)};
  queued_bytes_ += size;
  queue_.push_back({channel, std::move(m)});
  wake_.notify_one();
}

void Recorder::run() {
  const auto age = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(options_.max_chunk_age_s));
  std::unique_lock lock(mutex_);
  for (;;) {
    // Woken by a sample, by stop(), or to write a chunk that has grown old.
    wake_.wait_for(lock, age, [&] { return stopping_ || !queue_.empty(); });
    if (queue_.empty() && stopping_) return;
    std::deque<Queued> batch;
    batch.swap(queue_);
    queued_bytes_ = 0;
    lock.unlock();
    write_batch(batch);
    flush_old_chunk();
    lock.lock();
  }
}

void Recorder::flush_old_chunk() {
  std::lock_guard writing(writer_mutex_);
  if (!accepting_ || writer_.open_chunk_age_s() < options_.max_chunk_age_s) return;
  try {
    writer_.flush();
  } catch (const mcap::McapError& e) {
    std::lock_guard lock(mutex_);
    stopped_because_ = e.what();
    accepting_ = false;
  }
}

// Writes a batch without the queue's lock, so offer() never waits for the disk.
void Recorder::write_batch(std::deque<Queued>& batch) {
  for (auto& q : batch) {
    std::lock_guard writing(writer_mutex_);
    std::optional<std::string> failed;
    if (accepting_) {
      try {
        writer_.write(q.message);
      } catch (const mcap::McapError& e) {
        failed = e.what();
      }
    }
    const uint64_t bytes = writer_.bytes_written();
    std::lock_guard lock(mutex_);
    TopicCounts& c = counts_[static_cast<size_t>(q.channel)];
    if (!accepting_ || failed) {
      ++c.dropped;
      if (failed) stopped_because_ = *failed, accepting_ = false;
      continue;
    }
    ++c.written;
    bytes_written_ = bytes;
    if (options_.max_file_bytes && bytes >= options_.max_file_bytes) {
      stopped_because_ = fmt::format("the file reached its size limit ({} bytes)", bytes);
      accepting_ = false;
    }
  }
}

void Recorder::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && !thread_.joinable()) return;
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard writing(writer_mutex_);
  writer_.close();
  bytes_written_ = writer_.bytes_written();
}

std::optional<std::string> Recorder::stopped_because() const {
  std::lock_guard lock(mutex_);
  return stopped_because_;
}

std::vector<TopicCounts> Recorder::counts() const {
  std::lock_guard lock(mutex_);
  return counts_;
}

uint64_t Recorder::bytes_written() const {
  return bytes_written_;
}

}  // namespace afford::recorder
