#pragma once
// The Foxglove WebSocket protocol, subprotocol "foxglove.websocket.v1" (spec: foxglove/ws-protocol,
// docs/spec.md): JSON text messages with an "op" field, binary messages opening with a one-byte
// opcode, little-endian integers. This server implements the subset a live viewer needs:
//   server -> client: serverInfo, status, advertise, unadvertise (JSON); Message Data (binary 0x01:
//                     uint32 subscription id, uint64 receive timestamp ns, payload)
//   client -> server: subscribe, unsubscribe (JSON); other ops are answered with a warning status.
// Pure functions; the connection handling is foxglove/server.hpp.
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace flydar::ground::foxglove {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";
inline constexpr std::uint8_t kOpMessageData = 0x01;

using ChannelId = std::uint32_t;
using SubscriptionId = std::uint32_t;

struct Channel {
  ChannelId id = 0;
  std::string topic;             // e.g. "/flydar/scan"
  std::string encoding;          // message encoding: "json"
  std::string schema_name;       // e.g. "foxglove.LaserScan"
  std::string schema;            // the JSON Schema text
  std::string schema_encoding;   // "jsonschema"
};

enum class StatusLevel { Info = 0, Warning = 1, Error = 2 };

std::string server_info_json(std::string_view name, std::string_view session_id);
std::string advertise_json(const std::vector<Channel>& channels);
std::string unadvertise_json(const std::vector<ChannelId>& ids);
std::string status_json(StatusLevel level, std::string_view message);
// Opcode, subscription id and timestamp: the 13 bytes before a Message Data payload.
std::string message_data_prefix(SubscriptionId subscription, std::uint64_t timestamp_ns);

// A parsed client message.
struct Subscribe {
  std::vector<std::pair<SubscriptionId, ChannelId>> subscriptions;  // (id, channelId)
};
struct Unsubscribe {
  std::vector<SubscriptionId> ids;
};
struct UnsupportedOp {
  std::string op;
};
struct Malformed {
  std::string what;
};
using ClientMessage = std::variant<Subscribe, Unsubscribe, UnsupportedOp, Malformed>;

ClientMessage parse_client_message(std::string_view text);

}  // namespace flydar::ground::foxglove
