#pragma once
// The topics flydar-record and flydar-play know (every flydar/* topic of common/dds topics.hpp)
// and type-erased DDS endpoints for them: a recording reader hands each sample over as its CDR
// bytes; a playback writer publishes CDR bytes as a typed sample. Node-side code (Fast DDS).
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "flydar/dds/participant.hpp"

namespace flydar::record {

struct TopicType {
  std::string_view topic;      // "flydar/imu"
  std::string_view type_name;  // "flydar::msg::ImuSample"
};

// Every topic of the system, in the order of topics.hpp.
std::span<const TopicType> known_topics();
// nullptr if `topic` is not one of them.
const TopicType* find_topic(std::string_view topic);

// (topic, CDR bytes, source timestamp ns) for every valid sample, on Fast DDS's listener thread.
using SampleSink = std::function<void(std::string_view topic, std::vector<std::uint8_t> cdr, std::int64_t source_ns)>;

class RecordingReader {
 public:
  virtual ~RecordingReader() = default;
  virtual const std::string& topic() const = 0;
  virtual std::uint64_t received() const = 0;
  virtual std::uint64_t lost() const = 0;      // samples the middleware reports lost
  virtual std::uint64_t rejected() const = 0;  // samples refused for lack of reader resources
  virtual std::size_t matched() const = 0;
};

class PlaybackWriter {
 public:
  virtual ~PlaybackWriter() = default;
  virtual const std::string& topic() const = 0;
  // Deserialises `cdr` as the topic's type and publishes it. False if the bytes are not a valid
  // sample (counted by the caller) or Fast DDS refused the write.
  virtual bool write_cdr(std::span<const std::uint8_t> cdr) = 0;
  virtual std::size_t matched() const = 0;
  virtual bool wait_for_acknowledgments(std::chrono::milliseconds timeout) = 0;
  virtual int history_depth() const = 0;
};

// Reliable reader with the topic's bounded QoS (or the XML profile named after the topic).
// Throws std::invalid_argument for an unknown topic.
std::unique_ptr<RecordingReader> make_recording_reader(dds::Participant& participant, std::string_view topic,
                                                       SampleSink sink);
std::unique_ptr<PlaybackWriter> make_playback_writer(dds::Participant& participant, std::string_view topic);

}  // namespace flydar::record
