#include "flydar/record/recording.hpp"

#include <stdexcept>

#include "flydar/record/schema.hpp"

namespace flydar::record {
namespace {
mcap::WriterOptions writer_options(const RecordingConfig& c) {
  mcap::WriterOptions o;
  o.library = "flydar-record (flydar_mcap)";
  o.compression = c.compression;
  o.zstd_level = c.zstd_level;
  o.chunk_size_bytes = c.chunk_size_kib * 1024;
  o.fsync_chunks = c.fsync;
  return o;
}
std::uint64_t to_u64(std::int64_t ns) { return ns < 0 ? 0 : static_cast<std::uint64_t>(ns); }
}  // namespace

Recording::Recording(const RecordingConfig& config, const mcap::KeyValues& metadata)
    : config_(config), writer_(config.output_path, writer_options(config)) {
  writer_.add_metadata({"flydar.recording", metadata});
}

void Recording::add_topic(const std::string& topic, const std::string& type_name) {
  const std::string text = omgidl_schema_text(type_name);
  if (text.empty()) throw std::invalid_argument("no IDL text for type '" + type_name + "' (topic " + topic + ")");
  std::lock_guard lock(mutex_);
  const auto schema =
      writer_.add_schema(type_name, std::string(kSchemaEncoding),
                         mcap::ByteSpan(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  channels_[topic] = writer_.add_channel(schema, topic, std::string(kMessageEncoding));
  counters_[topic];
}

bool Recording::push(const std::string& topic, std::vector<std::uint8_t> cdr, std::int64_t log_ns,
                     std::int64_t publish_ns) {
  std::lock_guard lock(mutex_);
  const auto c = channels_.find(topic);
  if (c == channels_.end() || finished_) return false;
  TopicCounters& n = counters_[topic];
  ++n.received;
  if (queued_bytes_ + cdr.size() > config_.queue_limit_mib * 1024 * 1024) {
    ++n.dropped;
    return false;
  }
  queued_bytes_ += cdr.size();
  queue_.push_back({c->second, std::move(cdr), log_ns, publish_ns});
  return true;
}

void Recording::note_lost(const std::string& topic, std::uint64_t total_lost) {
  std::lock_guard lock(mutex_);
  auto it = counters_.find(topic);
  if (it != counters_.end()) it->second.lost = total_lost;
}

std::size_t Recording::drain(std::int64_t now_ns) {
  std::vector<Pending> batch;
  {
    std::lock_guard lock(mutex_);
    if (finished_) return 0;
    batch.swap(queue_);
    queued_bytes_ = 0;
  }
  // Only this thread writes the file; the mutex guards the queue and the counters.
  std::map<std::uint16_t, std::uint64_t> written;
  for (auto& p : batch) {
    const std::uint64_t chunks_before = writer_.statistics().chunk_count;
    if (chunk_opened_ns_ < 0) chunk_opened_ns_ = now_ns;
    writer_.write(p.channel, sequence_[p.channel]++, to_u64(p.log_ns), to_u64(p.publish_ns), p.data);
    if (writer_.statistics().chunk_count != chunks_before) chunk_opened_ns_ = -1;  // a full chunk went out
    ++written[p.channel];
  }
  if (chunk_opened_ns_ >= 0 && static_cast<double>(now_ns - chunk_opened_ns_) >= config_.flush_interval_s * 1e9) {
    writer_.flush_chunk();
    chunk_opened_ns_ = -1;
  }
  std::lock_guard lock(mutex_);
  for (auto& [topic, channel] : channels_) {
    auto w = written.find(channel);
    if (w != written.end()) counters_[topic].written += w->second;
  }
  return batch.size();
}

void Recording::finish(const mcap::KeyValues& extra) {
  if (finished_) return;
  drain(0);
  mcap::KeyValues kv = counters_metadata(counters());
  kv.insert(extra.begin(), extra.end());
  {
    std::lock_guard lock(mutex_);
    finished_ = true;
  }
  writer_.add_metadata({"flydar.counters", kv});
  writer_.close();
}

std::map<std::string, TopicCounters> Recording::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

std::uint64_t Recording::queued_bytes() const {
  std::lock_guard lock(mutex_);
  return queued_bytes_;
}

mcap::KeyValues counters_metadata(const std::map<std::string, TopicCounters>& counters) {
  mcap::KeyValues kv;
  for (const auto& [topic, c] : counters) {
    kv[topic + ".received"] = std::to_string(c.received);
    kv[topic + ".written"] = std::to_string(c.written);
    kv[topic + ".dropped"] = std::to_string(c.dropped);
    kv[topic + ".lost"] = std::to_string(c.lost);
  }
  return kv;
}

}  // namespace flydar::record
