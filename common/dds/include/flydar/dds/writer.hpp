#pragma once
// Typed DataWriter that owns its entity. Thread-safe write().
// Note: Fast DDS declares a global namespace ::dds, so write flydar::dds:: (or code inside
// namespace flydar) rather than `using namespace flydar; dds::...`, which is ambiguous.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include "flydar/dds/match_log.hpp"
#include "flydar/dds/participant.hpp"
#include "flydar/dds/qos.hpp"
#include "flydar/dds/types.hpp"

namespace flydar::dds {

template <typename T>
class Writer {
 public:
  Writer(Participant& participant, std::string_view topic, const EndpointOptions& options = {})
      : participant_(participant), topic_name_(topic) {
    listener_.topic = &topic_name_;
    auto* t = participant.topic(topic_name_, eprosima::fastdds::dds::TypeSupport(new typename PubSubTypeOf<T>::type()));
    writer_ = participant.publisher()->create_datawriter(t, writer_qos(participant.publisher(), topic, options),
                                                         &listener_);
    if (!writer_) throw std::runtime_error("cannot create DataWriter for " + topic_name_ + " (check its QoS profile)");
  }
  ~Writer() {
    if (writer_) {
      writer_->set_listener(nullptr);
      participant_.publisher()->delete_datawriter(writer_);
    }
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Publishes one sample; false if Fast DDS refused it (counted in failed()).
  bool write(const T& sample) {
    if (writer_->write(const_cast<T*>(&sample))) {
      ++written_;
      return true;
    }
    ++failed_;
    return false;
  }

  std::size_t matched() const { return static_cast<std::size_t>(listener_.matched.load()); }
  // Waits until at least n readers matched; false on timeout.
  bool wait_for_matched(std::size_t n, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (matched() < n) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }
  // Waits until every matched reliable reader acknowledged what was written; false on timeout.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    eprosima::fastrtps::Duration_t d(static_cast<long double>(timeout.count()) / 1e3L);
    return writer_->wait_for_acknowledgments(d) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  std::uint64_t written() const { return written_.load(); }
  std::uint64_t failed() const { return failed_.load(); }
  const std::string& topic_name() const { return topic_name_; }
  eprosima::fastdds::dds::DataWriter* raw() const { return writer_; }

 private:
  struct Listener : eprosima::fastdds::dds::DataWriterListener {
    std::atomic<int> matched{0};
    const std::string* topic = nullptr;
    void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                                const eprosima::fastdds::dds::PublicationMatchedStatus& info) override {
      matched.store(info.current_count);
      // A volatile topic delivers only what is written after this match: tests that must see every
      // sample from the start wait for this line (match_log.hpp).
      spdlog::debug("{}", writer_match_line(*topic, info.current_count));
    }
  };
  Participant& participant_;
  std::string topic_name_;
  Listener listener_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> failed_{0};
};

}  // namespace flydar::dds
