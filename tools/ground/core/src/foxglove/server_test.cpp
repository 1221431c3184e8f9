#include "flydar/ground/foxglove/server.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "flydar/ground/ws/client.hpp"

namespace flydar::ground::foxglove {
using nlohmann::json;
using namespace std::chrono_literals;

namespace {
ws::ServerOptions options() {
  ws::ServerOptions o;
  o.port = 0;
  return o;
}

json receive_json(ws::Client& c) {
  auto m = c.receive(5s);
  if (!m || m->opcode != ws::Opcode::Text) return json();
  return json::parse(m->payload);
}

struct Data {
  std::uint32_t subscription = 0;
  std::uint64_t timestamp_ns = 0;
  std::string payload;
};
std::optional<Data> receive_data(ws::Client& c, std::chrono::milliseconds timeout = 5s) {
  auto m = c.receive(timeout);
  if (!m || m->opcode != ws::Opcode::Binary || m->payload.size() < 13 || m->payload[0] != 0x01) return std::nullopt;
  Data d;
  for (int k = 0; k < 4; ++k) d.subscription |= std::uint32_t(std::uint8_t(m->payload[std::size_t(1 + k)])) << (8 * k);
  for (int k = 0; k < 8; ++k) d.timestamp_ns |= std::uint64_t(std::uint8_t(m->payload[std::size_t(5 + k)])) << (8 * k);
  d.payload = m->payload.substr(13);
  return d;
}

template <typename Pred>
bool eventually(Pred pred) {
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

// A connected client that has read serverInfo and the advertisement.
struct Connected {
  explicit Connected(Server& s) : client("127.0.0.1", s.port(), {std::string(kSubprotocol)}) {
    info = receive_json(client);
    advertise = receive_json(client);
  }
  ws::Client client;
  json info, advertise;
  void subscribe(std::uint32_t id, ChannelId channel) {
    client.send(ws::Opcode::Text, json{{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", channel}}}}}.dump());
  }
};
}  // namespace

TEST(FoxgloveServer, GreetsWithServerInfoAndTheChannels) {
  Server server(options(), "flydar-ground");
  const auto a = server.add_channel({"/a", "flydar.A", R"({"type":"object"})", false});
  const auto b = server.add_channel({"/b", "flydar.B", R"({"type":"object"})", true});
  Connected c(server);
  EXPECT_EQ(c.client.protocol(), kSubprotocol);
  EXPECT_EQ(c.info["op"], "serverInfo");
  EXPECT_EQ(c.info["name"], "flydar-ground");
  ASSERT_EQ(c.advertise["op"], "advertise");
  ASSERT_EQ(c.advertise["channels"].size(), 2u);
  EXPECT_EQ(c.advertise["channels"][0]["id"], a);
  EXPECT_EQ(c.advertise["channels"][1]["id"], b);
  EXPECT_EQ(c.advertise["channels"][1]["topic"], "/b");
  // A channel added later is advertised to clients already connected.
  const auto late = server.add_channel({"/late", "flydar.L", R"({"type":"object"})", false});
  const json adv = receive_json(c.client);
  EXPECT_EQ(adv["op"], "advertise");
  EXPECT_EQ(adv["channels"][0]["id"], late);
}

TEST(FoxgloveServer, SendsOnlySubscribedChannelsWithSubscriptionIdAndTimestamp) {
  Server server(options(), "t");
  const auto a = server.add_channel({"/a", "A", "{}", false});
  const auto b = server.add_channel({"/b", "B", "{}", false});
  Connected c(server);
  int built = 0;
  server.publish(a, 1, [&] { ++built; return std::string("nobody"); });
  EXPECT_EQ(built, 0);  // no subscriber: the payload is never built
  c.subscribe(42, b);
  ASSERT_TRUE(eventually([&] { return server.has_subscribers(b); }));
  EXPECT_FALSE(server.has_subscribers(a));
  server.publish(a, 2, [] { return std::string("not for you"); });
  server.publish(b, 1'234'567'890'123ull, [] { return std::string(R"({"x":1})"); });
  const auto d = receive_data(c.client);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->subscription, 42u);
  EXPECT_EQ(d->timestamp_ns, 1'234'567'890'123ull);
  EXPECT_EQ(d->payload, R"({"x":1})");
  // Unsubscribed: nothing more arrives.
  c.client.send(ws::Opcode::Text, R"({"op":"unsubscribe","subscriptionIds":[42]})");
  ASSERT_TRUE(eventually([&] { return !server.has_subscribers(b); }));
  server.publish(b, 3, [] { return std::string("late"); });
  EXPECT_FALSE(receive_data(c.client, 300ms).has_value());
}

TEST(FoxgloveServer, LatchedChannelReplaysTheLastMessageToNewSubscribers) {
  Server server(options(), "t");
  const auto map = server.add_channel({"/map", "foxglove.Grid", "{}", true});
  server.publish(map, 10, [] { return std::string("old map"); });
  server.publish(map, 20, [] { return std::string("current map"); });
  Connected c(server);
  c.subscribe(1, map);
  const auto d = receive_data(c.client);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->payload, "current map");
  EXPECT_EQ(d->timestamp_ns, 20u);
}

TEST(FoxgloveServer, AnswersBadRequestsWithStatus) {
  Server server(options(), "t");
  const auto a = server.add_channel({"/a", "A", "{}", false});
  Connected c(server);
  c.subscribe(1, 99);  // unknown channel
  json st = receive_json(c.client);
  EXPECT_EQ(st["op"], "status");
  EXPECT_EQ(st["level"], 1);
  EXPECT_NE(st["message"].get<std::string>().find("unknown channel 99"), std::string::npos);
  c.subscribe(1, a);
  c.subscribe(1, a);  // id already in use
  st = receive_json(c.client);
  EXPECT_NE(st["message"].get<std::string>().find("already in use"), std::string::npos) << st;
  c.client.send(ws::Opcode::Text, "{broken");
  EXPECT_NE(receive_json(c.client)["message"].get<std::string>().find("malformed"), std::string::npos);
  c.client.send(ws::Opcode::Text, R"({"op":"setParameters","parameters":[]})");
  EXPECT_NE(receive_json(c.client)["message"].get<std::string>().find("unsupported op 'setParameters'"), std::string::npos);
  c.client.send(ws::Opcode::Binary, std::string("\x01\x00\x00\x00\x00", 5));
  st = receive_json(c.client);
  EXPECT_EQ(st["level"], 2);
  EXPECT_EQ(server.counters().rejected_requests, 5u);
  // The connection survives all of it.
  server.publish(a, 1, [] { return std::string("still here"); });
  const auto d = receive_data(c.client);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->payload, "still here");
}

TEST(FoxgloveServer, EachClientHasItsOwnSubscriptions) {
  Server server(options(), "t");
  const auto a = server.add_channel({"/a", "A", "{}", false});
  Connected one(server), two(server);
  one.subscribe(5, a);
  two.subscribe(9, a);
  ASSERT_TRUE(eventually([&] { return server.counters().socket.clients == 2; }));
  ASSERT_TRUE(eventually([&] {
    // Both subscriptions registered: a publish reaches two queues.
    const auto before = server.counters().messages_queued;
    server.publish(a, 1, [] { return std::string("probe"); });
    return server.counters().messages_queued - before == 2;
  }));
  server.publish(a, 7, [] { return std::string("both"); });
  for (auto* c : {&one, &two}) {
    std::optional<Data> d;
    do {
      d = receive_data(c->client);
    } while (d && d->payload == "probe");
    ASSERT_TRUE(d.has_value());
    EXPECT_EQ(d->payload, "both");
    EXPECT_EQ(d->subscription, c == &one ? 5u : 9u);
  }
}

}  // namespace flydar::ground::foxglove
