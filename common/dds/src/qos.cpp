#include "flydar/dds/qos.hpp"

#include <cstdlib>
#include <string>

#include "flydar/dds/topics.hpp"

namespace flydar::dds {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using topics::QosFamily;

namespace {
constexpr int kHealthInstances = 64;
constexpr double kStreamHeartbeatPeriod_s = 0.1;

// FLYDAR_DDS_PIGGYBACK_HEARTBEATS=1 restores Fast DDS's own heartbeat scheme on Stream writers
// (bench-soak --compare runs its reference set so, to measure the difference side by side).
bool legacy_heartbeats() {
  const char* env = std::getenv("FLYDAR_DDS_PIGGYBACK_HEARTBEATS");
  return env && std::string_view(env) == "1";
}

template <typename Qos>
void apply_family(Qos& qos, std::string_view topic, const EndpointOptions& options) {
  const QosFamily family = topics::family_of(topic);
  qos.reliability().kind = options.best_effort ? BEST_EFFORT_RELIABILITY_QOS : RELIABLE_RELIABILITY_QOS;
  qos.history().kind = KEEP_LAST_HISTORY_QOS;
  switch (family) {
    case QosFamily::Stream: {
      const int depth = options.depth > 0 ? options.depth : topics::stream_depth(topic);
      qos.durability().kind = VOLATILE_DURABILITY_QOS;
      qos.history().depth = depth;
      qos.resource_limits().max_instances = 1;
      qos.resource_limits().max_samples_per_instance = depth;
      qos.resource_limits().max_samples = depth;
      break;
    }
    case QosFamily::Latest:
      qos.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
      qos.history().depth = options.depth > 0 ? options.depth : 1;
      qos.resource_limits().max_instances = 1;
      qos.resource_limits().max_samples_per_instance = qos.history().depth;
      qos.resource_limits().max_samples = qos.history().depth;
      break;
    case QosFamily::Health:
      qos.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
      qos.history().depth = 1;
      // Keyed KEEP_LAST: max_samples must cover instances x samples per instance.
      qos.resource_limits().max_instances = kHealthInstances;
      qos.resource_limits().max_samples_per_instance = 1;
      qos.resource_limits().max_samples = kHealthInstances;
      break;
  }
  qos.resource_limits().allocated_samples = std::min(qos.resource_limits().max_samples, 64);
}
}  // namespace

DataWriterQos writer_qos(Publisher* publisher, std::string_view topic, const EndpointOptions& options) {
  DataWriterQos qos = publisher->get_default_datawriter_qos();
  if (options.from_profile && publisher->get_datawriter_qos_from_profile(std::string(topic), qos) == ReturnCode_t::RETCODE_OK)
    return qos;
  apply_family(qos, topic, options);
  // Writers never block a flying process for long when a reliable reader is slow: with KEEP_LAST
  // the oldest unacknowledged sample is replaced; max_blocking_time bounds write() otherwise.
  qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 50'000'000);
  qos.publish_mode().kind = options.async_publish ? ASYNCHRONOUS_PUBLISH_MODE : SYNCHRONOUS_PUBLISH_MODE;
  if (topics::family_of(topic) == QosFamily::Stream && !legacy_heartbeats()) {
    // A KEEP_LAST history is full in steady state, and Fast DDS then piggybacks a HEARTBEAT on
    // every DATA: every reader schedules an ACKNACK per sample, and the writer walks its whole
    // history (1 s of samples) for each ACKNACK. Heartbeats on a short period instead: repairs
    // start within kStreamHeartbeatPeriod_s, ~1/100 of the acknowledgement traffic at 1 kHz.
    qos.reliable_writer_qos().disable_heartbeat_piggyback = true;
    qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(static_cast<long double>(kStreamHeartbeatPeriod_s));
  }
  if (options.heartbeat_period_s > 0) {
    // Readers acknowledge on heartbeats: a short period makes wait_for_acknowledgments() prompt.
    qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(static_cast<long double>(options.heartbeat_period_s));
  }
  qos.data_sharing().off();
  return qos;
}

DataReaderQos reader_qos(Subscriber* subscriber, std::string_view topic, const EndpointOptions& options) {
  DataReaderQos qos = subscriber->get_default_datareader_qos();
  if (options.from_profile && subscriber->get_datareader_qos_from_profile(std::string(topic), qos) == ReturnCode_t::RETCODE_OK)
    return qos;
  apply_family(qos, topic, options);
  qos.data_sharing().off();
  return qos;
}

}  // namespace flydar::dds
