#pragma once
// The recorder's core (no DDS): topics -> MCAP channels with their omgidl schemas, a bounded
// queue between the middleware's threads and the file, per-topic counters, a chunk flush at least
// every flush_interval_s (so a crash loses at most that much), and the final metadata records.
//
//   Recording rec(config, {{"host", ...}, {"command_line", ...}});
//   rec.add_topic("flydar/imu", "flydar::msg::ImuSample");
//   rec.push("flydar/imu", cdr, log_ns, publish_ns);   // any thread; false: dropped (queue full)
//   rec.drain(now_ns);                                  // writer thread: queue -> file
//   rec.finish();                                       // counters metadata, summary, footer
//
// Never loses a sample silently: a sample that finds the queue full is dropped and counted
// ("queue_full"), samples the middleware lost are reported with note_lost(), and both end up in
// Health and in the file's "flydar.counters" metadata.
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "flydar/mcap/writer.hpp"

namespace flydar::record {

struct RecordingConfig {
  std::string output_path;
  mcap::Compression compression = mcap::Compression::Zstd;
  int zstd_level = 3;
  std::uint64_t chunk_size_kib = 1024;  // a chunk is written once it holds this much
  double flush_interval_s = 1.0;        // ...or once its oldest data is this old
  std::uint64_t queue_limit_mib = 64;   // bytes waiting for the file before samples are dropped
  bool fsync = true;                    // fsync each chunk (power-loss safety)
};

struct TopicCounters {
  std::uint64_t received = 0;  // handed to push()
  std::uint64_t written = 0;   // in the file
  std::uint64_t dropped = 0;   // queue full
  std::uint64_t lost = 0;      // reported lost by the middleware
};

class Recording {
 public:
  // Creates the file; `metadata` becomes the "flydar.recording" metadata record at once.
  Recording(const RecordingConfig& config, const mcap::KeyValues& metadata);
  // Registers a topic (channel + schema). Throws std::invalid_argument for a type without IDL text.
  void add_topic(const std::string& topic, const std::string& type_name);
  // Thread-safe. False if the sample was dropped (queue full) or the topic is unknown.
  bool push(const std::string& topic, std::vector<std::uint8_t> cdr, std::int64_t log_ns, std::int64_t publish_ns);
  // Records the middleware's running total of lost samples of a topic.
  void note_lost(const std::string& topic, std::uint64_t total_lost);
  // Writes what is queued; writes the chunk if it has waited flush_interval_s since its first
  // message (by `now_ns`). Returns the number of messages written.
  std::size_t drain(std::int64_t now_ns);
  // Drains, writes "flydar.counters" (and `extra` entries), closes the file. Idempotent.
  void finish(const mcap::KeyValues& extra = {});

  std::map<std::string, TopicCounters> counters() const;
  std::uint64_t queued_bytes() const;
  const std::string& path() const { return config_.output_path; }

 private:
  struct Pending {
    std::uint16_t channel;
    std::vector<std::uint8_t> data;
    std::int64_t log_ns, publish_ns;
  };
  RecordingConfig config_;
  mcap::Writer writer_;
  mutable std::mutex mutex_;
  std::vector<Pending> queue_;
  std::uint64_t queued_bytes_ = 0;
  std::map<std::string, std::uint16_t> channels_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  std::map<std::string, TopicCounters> counters_;
  std::int64_t chunk_opened_ns_ = -1;  // when the open chunk got its first message (-1: empty)
  bool finished_ = false;
};

// "flydar.counters" entries: "<topic>.received", ".written", ".dropped", ".lost" for each topic.
mcap::KeyValues counters_metadata(const std::map<std::string, TopicCounters>& counters);

}  // namespace flydar::record
