#pragma once
// A small WebSocket server (RFC 6455) on POSIX sockets: one thread polls the listening socket and
// every client; other threads queue messages with send(), which never blocks.
//
// - Handshake (ws/handshake.hpp) with a subprotocol chosen when the client offers it; requests
//   that are not WebSocket upgrades get an HTTP error and are closed; at most max_clients at once
//   (503 beyond).
// - Frames (ws/frame.hpp): pings are answered with pongs, a close is echoed and the connection
//   closed, protocol violations close with the matching status code (1002, 1007, 1009).
// - Keep-alive: a ping after ping_period_s without traffic from the client, closed (1001) after
//   idle_timeout_s without any.
// - Back-pressure: each client has a bounded queue (queue_max_bytes, queue_max_frames). A message
//   queued as droppable displaces the oldest droppable messages not yet being sent, or is dropped
//   itself; every drop is counted. Protocol messages (droppable = false) are never dropped; a
//   client whose queue of those passes 4 x queue_max_bytes is closed (1008) as too slow.
// - Message bodies are shared between clients (std::shared_ptr), so a map sent to five clients is
//   held once; only the small per-client prefix is copied.
//
// Handler callbacks run on the server thread, never with the server's lock held: they may call
// send() and close().
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "flydar/ground/ws/frame.hpp"

namespace flydar::ground::ws {

struct ServerOptions {
  std::string bind_address = "127.0.0.1";    // IPv4 address to listen on ("0.0.0.0": every interface)
  std::uint16_t port = 8765;                 // 0: an ephemeral port (Server::port() tells which)
  std::string subprotocol;                   // Sec-WebSocket-Protocol chosen when the client offers it
  std::size_t max_clients = 16;
  std::size_t queue_max_bytes = 16u << 20;   // per client, queued but not yet sent
  std::size_t queue_max_frames = 1024;       // per client
  std::size_t max_message_bytes = 1u << 20;  // largest message accepted from a client
  double ping_period_s = 10.0;
  double idle_timeout_s = 30.0;
  double handshake_timeout_s = 5.0;
};

using ClientId = std::uint64_t;

class Handler {
 public:
  virtual ~Handler() = default;
  virtual void on_open(ClientId /*client*/, const std::string& /*peer*/) {}
  // A complete text or binary message.
  virtual void on_message(ClientId /*client*/, const Message& /*message*/) {}
  virtual void on_close(ClientId /*client*/) {}
};

struct ServerStats {
  std::uint64_t accepted = 0;             // TCP connections accepted
  std::uint64_t opened = 0;               // handshakes completed
  std::uint64_t rejected = 0;             // handshakes refused (bad request, too many clients)
  std::uint64_t closed = 0;               // opened connections that ended
  std::uint64_t protocol_errors = 0;      // connections failed for a framing violation
  std::uint64_t messages_received = 0;
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_dropped = 0;       // droppable messages discarded for a full queue
  std::uint64_t bytes_sent = 0;
  std::size_t clients = 0;                // open now
};

struct ClientStats {
  ClientId id = 0;
  std::string peer;                       // "address:port"
  std::size_t queued_bytes = 0;
  std::size_t queued_frames = 0;
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_dropped = 0;
};

class Server {
 public:
  // Binds and listens; std::runtime_error naming the address and port if that fails (in use,
  // bad address). The poll thread starts here.
  Server(const ServerOptions& options, Handler& handler);
  ~Server();  // closes every connection and joins the thread
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  std::uint16_t port() const { return port_; }

  // Queues one message (payload = prefix + *body) for an open client; thread-safe, never blocks.
  // False if the client is unknown or closing, or the message was dropped for a full queue.
  bool send(ClientId client, Opcode opcode, std::string prefix, std::shared_ptr<const std::string> body,
            bool droppable);
  bool send_text(ClientId client, std::string text);
  // Starts the closing handshake (the connection ends once the close frame is out).
  void close(ClientId client, std::uint16_t code, std::string_view reason);

  ServerStats stats() const;
  std::vector<ClientStats> client_stats() const;

 private:
  struct Client;
  struct Event;
  void run();
  void accept_clients();
  void read_client(Client& c, std::vector<Event>& events);
  void handle_frames(Client& c, std::vector<Event>& events);
  void flush_client(Client& c);
  void check_timers(Client& c, std::int64_t now_ns);
  bool enqueue(Client& c, std::string head, std::shared_ptr<const std::string> body, bool droppable);
  void enqueue_control(Client& c, Opcode opcode, std::string payload);
  void start_close(Client& c, std::uint16_t code, std::string_view reason);
  void wake();

  ServerOptions options_;
  Handler& handler_;
  int listen_fd_ = -1;
  int wake_fd_ = -1;
  std::uint16_t port_ = 0;
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<Client>> clients_;
  ClientId next_id_ = 1;
  ServerStats stats_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace flydar::ground::ws
