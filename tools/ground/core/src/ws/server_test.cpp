#include "flydar/ground/ws/server.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "flydar/ground/ws/client.hpp"

namespace flydar::ground::ws {
namespace {
using namespace std::chrono_literals;

// Echoes every message back and records what happened.
class EchoHandler : public Handler {
 public:
  Server* server = nullptr;
  std::atomic<int> opened{0}, closed{0};
  void on_open(ClientId, const std::string&) override { ++opened; }
  void on_message(ClientId c, const Message& m) override {
    server->send(c, m.opcode, m.payload, nullptr, false);
  }
  void on_close(ClientId) override { ++closed; }
};

ServerOptions test_options() {
  ServerOptions o;
  o.port = 0;
  o.subprotocol = "test.v1";
  return o;
}

template <typename Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout = 5000ms) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}
}  // namespace

TEST(WsServer, HandshakeSelectsTheOfferedSubprotocolAndEchoes) {
  EchoHandler h;
  Server server(test_options(), h);
  h.server = &server;
  Client c("127.0.0.1", server.port(), {"other", "test.v1"});
  EXPECT_EQ(c.protocol(), "test.v1");
  ASSERT_TRUE(eventually([&] { return h.opened == 1; }));
  c.send(Opcode::Text, "hello");
  const std::string big(200000, 'b');
  c.send(Opcode::Binary, big);
  auto m1 = c.receive(5s);
  ASSERT_TRUE(m1.has_value());
  EXPECT_EQ(m1->opcode, Opcode::Text);
  EXPECT_EQ(m1->payload, "hello");
  auto m2 = c.receive(5s);
  ASSERT_TRUE(m2.has_value());
  EXPECT_EQ(m2->opcode, Opcode::Binary);
  EXPECT_EQ(m2->payload, big);
  EXPECT_EQ(server.stats().clients, 1u);
}

TEST(WsServer, NoSubprotocolWhenTheClientOffersNone) {
  EchoHandler h;
  Server server(test_options(), h);
  h.server = &server;
  Client c("127.0.0.1", server.port());
  EXPECT_EQ(c.protocol(), "");
}

TEST(WsServer, AnswersPingsWithPongs) {
  EchoHandler h;
  Server server(test_options(), h);
  h.server = &server;
  Client c("127.0.0.1", server.port());
  c.send(Opcode::Ping, "are you there");
  auto m = c.receive(5s);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->opcode, Opcode::Pong);
  EXPECT_EQ(m->payload, "are you there");
}

TEST(WsServer, EchoesACloseAndEndsTheConnection) {
  EchoHandler h;
  Server server(test_options(), h);
  h.server = &server;
  Client c("127.0.0.1", server.port());
  c.send(Opcode::Close, close_payload(close_code::kNormal, "done"));
  auto m = c.receive(5s);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->opcode, Opcode::Close);
  EXPECT_EQ(m->close_code, close_code::kNormal);
  EXPECT_FALSE(c.receive(5s).has_value());
  EXPECT_TRUE(c.eof());
  EXPECT_TRUE(eventually([&] { return h.closed == 1; }));
}

TEST(WsServer, FailsTheConnectionOnAnUnmaskedClientFrame) {
  EchoHandler h;
  Server server(test_options(), h);
  h.server = &server;
  Client c("127.0.0.1", server.port());
  c.send_raw(encode_frame(Opcode::Text, "not masked"));
  auto m = c.receive(5s);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->opcode, Opcode::Close);
  EXPECT_EQ(m->close_code, close_code::kProtocolError);
  EXPECT_FALSE(c.receive(5s).has_value());
  EXPECT_TRUE(c.eof());
  EXPECT_EQ(server.stats().protocol_errors, 1u);
}

TEST(WsServer, RejectsPlainHttpAndTooManyClients) {
  EchoHandler h;
  ServerOptions o = test_options();
  o.max_clients = 1;
  Server server(o, h);
  h.server = &server;
  const std::string reply = Client::raw_exchange("127.0.0.1", server.port(), "GET / HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_EQ(reply.rfind("HTTP/1.1 400", 0), 0u) << reply;
  Client first("127.0.0.1", server.port());
  ASSERT_TRUE(eventually([&] { return h.opened == 1; }));
  try {
    Client second("127.0.0.1", server.port());
    ADD_FAILURE() << "a second client was accepted beyond max_clients = 1";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("503"), std::string::npos) << e.what();
  }
  EXPECT_EQ(server.stats().rejected, 2u);
}

TEST(WsServer, PingsAnIdleClientAndClosesItAfterTheTimeout) {
  EchoHandler h;
  ServerOptions o = test_options();
  o.ping_period_s = 0.2;
  o.idle_timeout_s = 0.8;
  Server server(o, h);
  h.server = &server;
  Client c("127.0.0.1", server.port());
  bool pinged = false, closed = false;
  for (int i = 0; i < 20 && !closed; ++i) {
    auto m = c.receive(500ms);
    if (!m) continue;
    pinged = pinged || m->opcode == Opcode::Ping;  // deliberately never answered
    if (m->opcode == Opcode::Close) {
      closed = true;
      EXPECT_EQ(m->close_code, close_code::kGoingAway);
    }
  }
  EXPECT_TRUE(pinged);
  EXPECT_TRUE(closed);
}

// A client that stops reading loses its oldest droppable messages; send() never blocks, and a
// client that keeps reading gets everything.
TEST(WsServer, SlowClientDropsWithoutBlockingOthers) {
  EchoHandler h;
  ServerOptions o = test_options();
  o.queue_max_bytes = 256 * 1024;
  o.queue_max_frames = 64;
  Server server(o, h);
  h.server = &server;
  Client slow("127.0.0.1", server.port());
  Client fast("127.0.0.1", server.port());
  ASSERT_TRUE(eventually([&] { return server.client_stats().size() == 2; }));
  const auto ids = server.client_stats();
  const ClientId slow_id = ids[0].id, fast_id = ids[1].id;

  constexpr int kMessages = 400;
  auto body = std::make_shared<const std::string>(64 * 1024, 'm');
  std::atomic<int> fast_received{0};
  std::thread reader([&] {
    while (fast_received < kMessages) {
      auto m = fast.receive(10s);
      if (!m) break;
      if (m->opcode == Opcode::Binary) ++fast_received;
    }
  });

  for (int i = 0; i < kMessages; ++i) {
    server.send(slow_id, Opcode::Binary, std::to_string(i) + ":", body, true);  // may displace older ones
    // The fast client must not lose anything: pace the sender to what the fast reader has taken
    // (at most three messages in flight: less than its queue holds).
    while (i - fast_received > 2) std::this_thread::sleep_for(1ms);
    EXPECT_TRUE(server.send(fast_id, Opcode::Binary, std::to_string(i) + ":", body, true));
  }
  reader.join();
  EXPECT_EQ(fast_received, kMessages);
  auto stats_of = [&](ClientId id) {
    for (const auto& c : server.client_stats()) {
      if (c.id == id) return c;
    }
    return ClientStats{};
  };
  const std::uint64_t dropped = stats_of(slow_id).frames_dropped;
  EXPECT_GT(dropped, 0u);
  EXPECT_EQ(stats_of(fast_id).frames_dropped, 0u);
  EXPECT_LE(stats_of(slow_id).queued_bytes, o.queue_max_bytes);
  // Now the slow client reads: it gets the newest messages, in order, and every one it does not
  // get was counted as dropped.
  int got = 0, last = -1;
  while (auto m = slow.receive(1000ms)) {
    if (m->opcode != Opcode::Binary) continue;
    const int index = std::stoi(m->payload.substr(0, m->payload.find(':')));
    EXPECT_GT(index, last);
    last = index;
    ++got;
  }
  EXPECT_EQ(last, kMessages - 1);
  EXPECT_EQ(static_cast<std::uint64_t>(got) + dropped, static_cast<std::uint64_t>(kMessages));
  EXPECT_EQ(server.stats().frames_dropped, dropped);
}

TEST(WsServer, ReportsAPortInUse) {
  EchoHandler h;
  Server first(test_options(), h);
  ServerOptions o = test_options();
  o.port = first.port();
  try {
    Server second(o, h);
    ADD_FAILURE() << "bound a port already in use";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(first.port())), std::string::npos) << e.what();
  }
}

}  // namespace flydar::ground::ws
