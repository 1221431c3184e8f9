#include "flydar/ground/foxglove/protocol.hpp"

#include <nlohmann/json.hpp>

namespace flydar::ground::foxglove {
using nlohmann::json;

std::string server_info_json(std::string_view name, std::string_view session_id) {
  json j = {{"op", "serverInfo"},
            {"name", name},
            {"capabilities", json::array()},
            {"metadata", json::object()},
            {"sessionId", session_id}};
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string advertise_json(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string unadvertise_json(const std::vector<ChannelId>& ids) {
  return json{{"op", "unadvertise"}, {"channelIds", ids}}.dump();
}

std::string status_json(StatusLevel level, std::string_view message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string message_data_prefix(SubscriptionId subscription, std::uint64_t timestamp_ns) {
  std::string p(13, '\0');
  p[0] = static_cast<char>(kOpMessageData);
  for (int k = 0; k < 4; ++k) p[std::size_t(1 + k)] = static_cast<char>((subscription >> (8 * k)) & 0xFF);
  for (int k = 0; k < 8; ++k) p[std::size_t(5 + k)] = static_cast<char>((timestamp_ns >> (8 * k)) & 0xFF);
  return p;
}

namespace {
// A JSON number that is a whole value in [0, 2^32).
bool as_u32(const json& v, std::uint32_t& out) {
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > 0xFFFFFFFFull) return false;
    out = static_cast<std::uint32_t>(u);
    return true;
  }
  if (v.is_number_integer()) return false;  // negative
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (!(d >= 0 && d <= 4294967295.0) || d != static_cast<double>(static_cast<std::uint64_t>(d))) return false;
    out = static_cast<std::uint32_t>(d);
    return true;
  }
  return false;
}
}  // namespace

ClientMessage parse_client_message(std::string_view text) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) return Malformed{"not valid JSON"};
  if (!j.is_object()) return Malformed{"not a JSON object"};
  const auto op = j.find("op");
  if (op == j.end() || !op->is_string()) return Malformed{"no \"op\" string"};
  const std::string name = op->get<std::string>();
  if (name == "subscribe") {
    const auto subs = j.find("subscriptions");
    if (subs == j.end() || !subs->is_array()) return Malformed{"subscribe: no \"subscriptions\" array"};
    Subscribe s;
    for (const auto& item : *subs) {
      std::uint32_t id = 0, channel = 0;
      if (!item.is_object() || !item.contains("id") || !item.contains("channelId") || !as_u32(item["id"], id) ||
          !as_u32(item["channelId"], channel)) {
        return Malformed{"subscribe: each subscription needs unsigned \"id\" and \"channelId\""};
      }
      s.subscriptions.emplace_back(id, channel);
    }
    return s;
  }
  if (name == "unsubscribe") {
    const auto ids = j.find("subscriptionIds");
    if (ids == j.end() || !ids->is_array()) return Malformed{"unsubscribe: no \"subscriptionIds\" array"};
    Unsubscribe u;
    for (const auto& item : *ids) {
      std::uint32_t id = 0;
      if (!as_u32(item, id)) return Malformed{"unsubscribe: subscription ids must be unsigned integers"};
      u.ids.push_back(id);
    }
    return u;
  }
  return UnsupportedOp{name};
}

}  // namespace flydar::ground::foxglove
