#include "flydar/ground/foxglove/protocol.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace flydar::ground::foxglove {
using nlohmann::json;

TEST(FoxgloveProtocol, MessageDataPrefixIsLittleEndian) {
  const std::string p = message_data_prefix(0x04030201u, 0x0807060504030201ull);
  ASSERT_EQ(p.size(), 13u);
  const std::uint8_t expected[13] = {0x01, 0x01, 0x02, 0x03, 0x04, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08};
  for (std::size_t i = 0; i < 13; ++i) EXPECT_EQ(static_cast<std::uint8_t>(p[i]), expected[i]) << i;
}

TEST(FoxgloveProtocol, ServerInfoAndAdvertiseHaveTheSpecFields) {
  const json info = json::parse(server_info_json("flydar-ground", "123"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "flydar-ground");
  EXPECT_TRUE(info["capabilities"].is_array());
  EXPECT_EQ(info["sessionId"], "123");

  Channel c{7, "/flydar/scan", "json", "foxglove.LaserScan", "{\"type\":\"object\"}", "jsonschema"};
  const json adv = json::parse(advertise_json({c}));
  EXPECT_EQ(adv["op"], "advertise");
  ASSERT_EQ(adv["channels"].size(), 1u);
  const auto& ch = adv["channels"][0];
  EXPECT_EQ(ch["id"], 7);
  EXPECT_EQ(ch["topic"], "/flydar/scan");
  EXPECT_EQ(ch["encoding"], "json");
  EXPECT_EQ(ch["schemaName"], "foxglove.LaserScan");
  EXPECT_EQ(ch["schema"], "{\"type\":\"object\"}");
  EXPECT_EQ(ch["schemaEncoding"], "jsonschema");

  const json st = json::parse(status_json(StatusLevel::Warning, "careful"));
  EXPECT_EQ(st["op"], "status");
  EXPECT_EQ(st["level"], 1);
  EXPECT_EQ(st["message"], "careful");
  EXPECT_EQ(json::parse(unadvertise_json({1, 2}))["channelIds"], json::array({1, 2}));
}

TEST(FoxgloveProtocol, ParsesSubscribeAndUnsubscribe) {
  // The examples of the specification.
  const auto s = parse_client_message(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":1,"channelId":5}]})");
  ASSERT_TRUE(std::holds_alternative<Subscribe>(s));
  const auto& subs = std::get<Subscribe>(s).subscriptions;
  ASSERT_EQ(subs.size(), 2u);
  EXPECT_EQ(subs[0], (std::pair<SubscriptionId, ChannelId>{0, 3}));
  EXPECT_EQ(subs[1], (std::pair<SubscriptionId, ChannelId>{1, 5}));
  const auto u = parse_client_message(R"({"op":"unsubscribe","subscriptionIds":[0,1]})");
  ASSERT_TRUE(std::holds_alternative<Unsubscribe>(u));
  EXPECT_EQ(std::get<Unsubscribe>(u).ids, (std::vector<SubscriptionId>{0, 1}));
}

TEST(FoxgloveProtocol, MalformedAndUnsupportedRequests) {
  EXPECT_TRUE(std::holds_alternative<UnsupportedOp>(parse_client_message(R"({"op":"getParameters","parameterNames":[]})")));
  for (const char* bad : {"not json", "[1,2]", R"({"no":"op"})", R"({"op":5})", R"({"op":"subscribe"})",
                          R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"channelId":1}]})",
                          R"({"op":"unsubscribe","subscriptionIds":["a"]})"}) {
    EXPECT_TRUE(std::holds_alternative<Malformed>(parse_client_message(bad))) << bad;
  }
}

}  // namespace flydar::ground::foxglove
