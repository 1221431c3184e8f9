#include "flydar/record/endpoints.hpp"

#include <stdexcept>

#include "flydar/dds/reader.hpp"
#include "flydar/dds/topics.hpp"
#include "flydar/dds/writer.hpp"
#include "flydar/record/cdr.hpp"

namespace flydar::record {
namespace {

constexpr TopicType kTopics[] = {
    {topics::kImu, "flydar::msg::ImuSample"},       {topics::kRate, "flydar::msg::RateEstimate"},
    {topics::kImuBatch, "flydar::msg::ImuBatch"},
    {topics::kLaser, "flydar::msg::RangeBatch"},    {topics::kScan, "flydar::msg::PlanarScan"},
    {topics::kPose, "flydar::msg::Pose2DStamped"},  {topics::kMap, "flydar::msg::OccupancyGrid"},
    {topics::kHealth, "flydar::msg::Health"},       {topics::kTruthRate, "flydar::msg::TruthRate"},
    {topics::kTruthPose, "flydar::msg::TruthPose"}, {topics::kTruthLaser, "flydar::msg::TruthLaser"},
};

template <typename T>
class TypedRecordingReader final : public RecordingReader {
 public:
  TypedRecordingReader(dds::Participant& p, std::string_view topic, SampleSink sink)
      : topic_(topic),
        sink_(std::move(sink)),
        // The callback may run before this constructor returns (transient-local history): it
        // touches only the members initialised above.
        reader_(p, topic, [this](const T& sample, const eprosima::fastdds::dds::SampleInfo& info) {
          const auto& ts = info.source_timestamp;
          const std::int64_t source_ns = static_cast<std::int64_t>(ts.seconds()) * 1'000'000'000 + ts.nanosec();
          sink_(topic_, to_cdr<typename dds::PubSubTypeOf<T>::type>(sample), source_ns);
        }) {}
  const std::string& topic() const override { return topic_; }
  std::uint64_t received() const override { return reader_.received(); }
  std::uint64_t lost() const override { return reader_.lost(); }
  std::uint64_t rejected() const override { return reader_.rejected(); }
  std::size_t matched() const override { return reader_.matched(); }

 private:
  std::string topic_;
  SampleSink sink_;
  dds::Reader<T> reader_;
};

template <typename T>
class TypedPlaybackWriter final : public PlaybackWriter {
 public:
  // A player waits for acknowledgments (--fast); readers acknowledge when the writer sends a
  // heartbeat, by default every 3 s. Heartbeats every 50 ms keep those waits short.
  TypedPlaybackWriter(dds::Participant& p, std::string_view topic) : writer_(p, topic, playback_options()) {}
  const std::string& topic() const override { return writer_.topic_name(); }
  bool write_cdr(std::span<const std::uint8_t> cdr) override {
    const auto sample = from_cdr<typename dds::PubSubTypeOf<T>::type, T>(cdr);
    return sample && writer_.write(*sample);
  }
  std::size_t matched() const override { return writer_.matched(); }
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) override {
    return writer_.wait_for_acknowledgments(timeout);
  }
  int history_depth() const override { return writer_.raw()->get_qos().history().depth; }

 private:
  static dds::EndpointOptions playback_options() {
    dds::EndpointOptions o;
    o.heartbeat_period_s = 0.05;
    return o;
  }
  dds::Writer<T> writer_;
};

// Calls f.template operator()<T>() with the contract type of `topic`.
template <typename F>
auto with_type(std::string_view topic, F&& f) {
  using namespace msg;
  if (topic == topics::kImu) return f.template operator()<ImuSample>();
  if (topic == topics::kImuBatch) return f.template operator()<ImuBatch>();
  if (topic == topics::kRate) return f.template operator()<RateEstimate>();
  if (topic == topics::kLaser) return f.template operator()<RangeBatch>();
  if (topic == topics::kScan) return f.template operator()<PlanarScan>();
  if (topic == topics::kPose) return f.template operator()<Pose2DStamped>();
  if (topic == topics::kMap) return f.template operator()<OccupancyGrid>();
  if (topic == topics::kHealth) return f.template operator()<Health>();
  if (topic == topics::kTruthRate) return f.template operator()<TruthRate>();
  if (topic == topics::kTruthPose) return f.template operator()<TruthPose>();
  if (topic == topics::kTruthLaser) return f.template operator()<TruthLaser>();
  throw std::invalid_argument("unknown topic '" + std::string(topic) + "'");
}

}  // namespace

std::span<const TopicType> known_topics() { return kTopics; }

const TopicType* find_topic(std::string_view topic) {
  for (const auto& t : kTopics) {
    if (t.topic == topic) return &t;
  }
  return nullptr;
}

std::unique_ptr<RecordingReader> make_recording_reader(dds::Participant& participant, std::string_view topic,
                                                       SampleSink sink) {
  return with_type(topic, [&]<typename T>() -> std::unique_ptr<RecordingReader> {
    return std::make_unique<TypedRecordingReader<T>>(participant, topic, std::move(sink));
  });
}

std::unique_ptr<PlaybackWriter> make_playback_writer(dds::Participant& participant, std::string_view topic) {
  return with_type(topic, [&]<typename T>() -> std::unique_ptr<PlaybackWriter> {
    return std::make_unique<TypedPlaybackWriter<T>>(participant, topic);
  });
}

}  // namespace flydar::record
