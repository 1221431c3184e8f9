#pragma once
// A sample <-> its CDR bytes exactly as Fast DDS puts them on the wire: XCDR1 (PLAIN_CDR,
// little-endian) with the 4-byte encapsulation header, produced by the fastddsgen-generated
// PubSubType of the type. These are the bytes an MCAP "cdr" channel stores.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <optional>
#include <span>
#include <vector>

namespace flydar::record {

// PubSub: the generated TopicDataType of T (e.g. flydar::msg::ImuSamplePubSubType).
template <typename PubSub, typename T>
std::vector<std::uint8_t> to_cdr(const T& sample) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<T*>(&sample))());
  if (!type.serialize(const_cast<T*>(&sample), &payload)) return {};
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

// nullopt if the bytes are not a valid serialisation of T (truncated, bad encapsulation, bounds).
template <typename PubSub, typename T>
std::optional<T> from_cdr(std::span<const std::uint8_t> bytes) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(bytes.size());
  T sample;
  try {
    if (!type.deserialize(&payload, &sample)) return std::nullopt;
  } catch (...) {  // Fast CDR throws on out-of-bounds lengths
    return std::nullopt;
  }
  return sample;
}

}  // namespace flydar::record
