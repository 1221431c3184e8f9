#pragma once
// A Foxglove WebSocket server (foxglove/protocol.hpp over ws/server.hpp): channels are added with
// their schema; each client gets serverInfo and the advertised channels on connection, subscribes
// to what it wants, and receives Message Data frames for its subscriptions only.
//
// publish() is thread-safe and never blocks (the DDS callbacks call it): the payload is built only
// if some client subscribes to the channel, held once, and queued for every subscriber; a slow
// client loses its oldest data messages (counted), never the others' and never the publisher's time.
// A latched channel keeps its last message and sends it at once to each new subscriber (the map).
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "flydar/ground/foxglove/protocol.hpp"
#include "flydar/ground/ws/server.hpp"

namespace flydar::ground::foxglove {

struct ChannelSpec {
  std::string topic;
  std::string schema_name;
  std::string schema;           // JSON Schema text
  bool latched = false;         // keep the last message for late subscribers
};

struct ServerCounters {
  std::uint64_t messages_published = 0;   // publish() calls that had a subscriber
  std::uint64_t messages_queued = 0;      // Message Data frames queued (one per subscriber)
  std::uint64_t rejected_requests = 0;    // malformed or invalid client requests
  ws::ServerStats socket;                 // connection and frame counts (frames_dropped: slow clients)
};

class Server final : private ws::Handler {
 public:
  // `name` goes into serverInfo. Binds at once (std::runtime_error if the port is taken).
  Server(const ws::ServerOptions& options, std::string name);
  ~Server() override;

  // Adds (and advertises) a channel; its id is stable for the server's life.
  ChannelId add_channel(const ChannelSpec& spec);
  bool has_subscribers(ChannelId channel) const;
  // Sends a message on `channel` stamped `timestamp_ns` (the sample's time) to every subscriber.
  // `make_payload` runs only when someone subscribes (or the channel is latched).
  void publish(ChannelId channel, std::uint64_t timestamp_ns, const std::function<std::string()>& make_payload);

  std::uint16_t port() const { return socket_->port(); }
  std::size_t clients() const;
  ServerCounters counters() const;

 private:
  struct ClientState {
    std::map<SubscriptionId, ChannelId> subscriptions;
  };
  struct Latched {
    std::uint64_t timestamp_ns = 0;
    std::shared_ptr<const std::string> payload;
  };
  void on_open(ws::ClientId client, const std::string& peer) override;
  void on_message(ws::ClientId client, const ws::Message& message) override;
  void on_close(ws::ClientId client) override;
  void send_status(ws::ClientId client, StatusLevel level, const std::string& text);

  std::string name_;
  std::string session_id_;
  mutable std::mutex mutex_;
  std::vector<Channel> channels_;
  std::map<ChannelId, bool> latched_channel_;
  std::map<ChannelId, Latched> latched_;
  std::map<ws::ClientId, ClientState> clients_;
  ServerCounters counters_;
  std::unique_ptr<ws::Server> socket_;  // last: its thread calls back into the members above
};

}  // namespace flydar::ground::foxglove
