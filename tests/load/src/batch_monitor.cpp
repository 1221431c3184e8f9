#include "batch_monitor.hpp"

#include <mutex>
#include <optional>

#include "flydar/common/time.hpp"
#include "flydar/dds/participant.hpp"
#include "flydar/dds/reader.hpp"
#include "flydar/dds/topics.hpp"

namespace flydar::load {

struct BatchMonitor::Impl {
  mutable std::mutex mutex;
  fault::TopicStats stats;
  std::optional<std::uint32_t> last_batch, last_sample;
  std::unique_ptr<flydar::dds::Participant> participant;
  std::unique_ptr<flydar::dds::Reader<msg::ImuBatch>> reader;

  // A sequence that went back is a restarted publisher; forward jumps are gaps.
  void step(std::optional<std::uint32_t>& last, std::uint32_t seq) {
    if (last) {
      if (seq > *last) {
        stats.seq_gaps += seq - *last - 1;
      } else {
        ++stats.seq_restarts;
      }
    }
    last = seq;
  }
  void note(const msg::ImuBatch& b) {
    std::lock_guard lock(mutex);
    step(last_batch, b.seq());
    for (const auto& s : b.samples()) step(last_sample, s.seq());
    ++stats.messages;
    stats.items += b.samples().size();
    stats.last_arrival_ns = stats.last_good_arrival_ns = monotonic_now_ns();
  }
};

BatchMonitor::BatchMonitor(int domain) : impl_(std::make_unique<Impl>()) {
  flydar::dds::ParticipantOptions po;
  po.name = "soak-batch-monitor";
  po.domain = domain;
  impl_->participant = std::make_unique<flydar::dds::Participant>(po);
  Impl* d = impl_.get();
  d->reader = std::make_unique<flydar::dds::Reader<msg::ImuBatch>>(
      *d->participant, topics::kImuBatch,
      [d](const msg::ImuBatch& b, const eprosima::fastdds::dds::SampleInfo&) { d->note(b); });
}

BatchMonitor::~BatchMonitor() = default;

fault::TopicStats BatchMonitor::stats() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->stats;
}

}  // namespace flydar::load
