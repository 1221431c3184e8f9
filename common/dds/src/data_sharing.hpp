#pragma once
// Fast DDS data-sharing delivery between processes of one host (opt-in), internal to flydar_dds.
//
// With data-sharing a writer keeps its history in a shared-memory segment (/dev/shm) and readers on
// the same host take samples from it, woken through a shared condition: no UDP send, receive or
// socket wake-up per sample. Fast DDS 2.9 uses it for an endpoint pair only when both ask for it
// (DataSharingQosPolicy AUTO), the type is bounded, unkeyed, the history memory policy is
// PREALLOCATED[_WITH_REALLOC] (the default), and DDS Security does not protect the topic (secure
// topics silently stay on the network path). Other pairs of the same endpoints keep using UDP.
//
// Opt-in, decided once per participant (and stored in its QoS as property kProperty):
//  - env FLYDAR_DDS_DATA_SHARING=1 (on) / 0 (off) wins;
//  - otherwise the participant profile of the loaded XML may carry
//      <property><name>flydar.data_sharing</name><value>on</value></property>
//  - otherwise off: the default stays UDPv4 only.
// Guards when on: /dev/shm must have kMinFreeShmBytes free (a full tmpfs turns writes into the
// mapped segment into SIGBUS), else it stays off with a warning; and segments that processes killed
// with -9 left behind (their pid no longer exists) are removed when a participant starts.
// Only Stream topics of fixed-size types use it (fixed_size_type()): ImuSample, RateEstimate.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <cstdint>
#include <string>
#include <string_view>

namespace flydar::dds::data_sharing {

inline constexpr const char* kProperty = "flydar.data_sharing";
inline constexpr std::uint64_t kMinFreeShmBytes = 64ull << 20;

// Decides for a participant about to be created (env, then the XML property), applies the guards
// and records the decision in `qos` (property kProperty = "on" / "off"). Returns it.
bool decide(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& participant_name);

// The decision recorded in a participant's QoS by decide().
bool enabled(const eprosima::fastdds::dds::DomainParticipant* participant);

// Removes /dev/shm/fast_datasharing_* segments of this host whose creating process is gone.
// Returns how many were removed.
int remove_stale_segments(const eprosima::fastrtps::rtps::GuidPrefix_t& own_prefix);

// Contract types whose serialised size is fixed (no sequence or string member). fastddsgen 2.3
// reports is_bounded() false for them, which keeps Fast DDS from sharing them; wraps `type` in a
// TopicDataType that delegates everything and reports is_bounded() true. Other types: unchanged.
eprosima::fastdds::dds::TypeSupport fixed_size_type(eprosima::fastdds::dds::TypeSupport type);
bool is_fixed_size(std::string_view type_name);

}  // namespace flydar::dds::data_sharing
