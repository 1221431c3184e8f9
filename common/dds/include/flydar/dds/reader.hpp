#pragma once
// Typed DataReader that owns its entity. Either a callback per sample (run on Fast DDS's listener
// thread; keep it short) or polling with take()/wait(). Counts samples the middleware reports lost.
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "flydar/dds/match_log.hpp"
#include "flydar/dds/participant.hpp"
#include "flydar/dds/qos.hpp"
#include "flydar/dds/types.hpp"

namespace flydar::dds {

template <typename T>
class Reader {
 public:
  using Callback = std::function<void(const T&, const eprosima::fastdds::dds::SampleInfo&)>;

  // Callback mode: every valid sample is handed to `on_sample` as it arrives.
  Reader(Participant& participant, std::string_view topic, Callback on_sample, const EndpointOptions& options = {})
      : participant_(participant), topic_name_(topic), callback_(std::move(on_sample)) {
    listener_.owner = this;
    auto* t = participant.topic(topic_name_, eprosima::fastdds::dds::TypeSupport(new typename PubSubTypeOf<T>::type()));
    reader_ = participant.subscriber()->create_datareader(t, reader_qos(participant.subscriber(), topic, options),
                                                          &listener_);
    if (!reader_) throw std::runtime_error("cannot create DataReader for " + topic_name_ + " (check its QoS profile)");
  }
  // Polling mode: take() what has arrived.
  Reader(Participant& participant, std::string_view topic, const EndpointOptions& options = {})
      : Reader(participant, topic, Callback{}, options) {}

  ~Reader() {
    if (reader_) {
      reader_->set_listener(nullptr);
      participant_.subscriber()->delete_datareader(reader_);
    }
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Moves up to `max` received samples into `out` (appending); returns how many.
  std::size_t take(std::vector<T>& out, std::size_t max = std::numeric_limits<std::size_t>::max()) {
    std::size_t n = 0;
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (n < max && reader_->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      out.push_back(std::move(sample));
      ++received_;
      ++n;
    }
    return n;
  }
  // Waits until unread data is available (polling mode); false on timeout.
  bool wait(std::chrono::milliseconds timeout) {
    eprosima::fastrtps::Duration_t d(static_cast<long double>(timeout.count()) / 1e3L);
    return reader_->wait_for_unread_message(d);
  }

  std::size_t matched() const { return static_cast<std::size_t>(listener_.matched.load()); }
  bool wait_for_matched(std::size_t n, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (matched() < n) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }
  std::uint64_t received() const { return received_.load(); }
  // Samples the middleware knows were lost (gaps on best-effort, or history overflow).
  std::uint64_t lost() const { return listener_.lost.load(); }
  // Samples rejected for lack of resources (reader history full).
  std::uint64_t rejected() const { return listener_.rejected.load(); }
  const std::string& topic_name() const { return topic_name_; }
  eprosima::fastdds::dds::DataReader* raw() const { return reader_; }

 private:
  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    Reader* owner = nullptr;
    std::atomic<int> matched{0};
    std::atomic<std::uint64_t> lost{0};
    std::atomic<std::uint64_t> rejected{0};
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      if (!owner->callback_) return;  // polling mode
      T sample;
      eprosima::fastdds::dds::SampleInfo info;
      while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        ++owner->received_;
        owner->callback_(sample, info);
      }
    }
    void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                                 const eprosima::fastdds::dds::SubscriptionMatchedStatus& info) override {
      matched.store(info.current_count);
      spdlog::debug("{}", reader_match_line(owner->topic_name_, info.current_count));
    }
    void on_sample_lost(eprosima::fastdds::dds::DataReader*, const eprosima::fastdds::dds::SampleLostStatus& s) override {
      lost.store(static_cast<std::uint64_t>(s.total_count));
    }
    void on_sample_rejected(eprosima::fastdds::dds::DataReader*,
                            const eprosima::fastrtps::SampleRejectedStatus& s) override {
      rejected.store(static_cast<std::uint64_t>(s.total_count));
    }
  };
  Participant& participant_;
  std::string topic_name_;
  Callback callback_;
  Listener listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::atomic<std::uint64_t> received_{0};
};

}  // namespace flydar::dds
