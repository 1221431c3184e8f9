#include "flydar/ground/ws/server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <deque>
#include <stdexcept>

#include "flydar/common/io/fd.hpp"
#include "flydar/common/time.hpp"
#include "flydar/ground/ws/handshake.hpp"

namespace flydar::ground::ws {
namespace {
constexpr std::size_t kReadChunk = 64 * 1024;
constexpr std::int64_t kCloseGraceNs = 2 * kNsPerSec;  // a closing client gets this long to drain

std::int64_t seconds_ns(double s) { return static_cast<std::int64_t>(s * 1e9); }
}  // namespace

struct Server::Event {
  enum class Kind { Open, Message, Close } kind;
  ClientId client;
  std::string peer;
  Message message;
};

struct OutFrame {
  std::string head;                          // frame header (+ per-client prefix)
  std::shared_ptr<const std::string> body;   // shared payload, may be null
  std::size_t sent = 0;                      // bytes of head + body already written
  bool droppable = false;
  std::size_t size() const { return head.size() + (body ? body->size() : 0); }
};

struct Server::Client {
  enum class State { Handshake, Open, Closing };
  ClientId id = 0;
  io::Fd fd;
  std::string peer;
  State state = State::Handshake;
  bool opened = false;              // on_open was delivered
  bool close_sent = false;
  bool close_after_flush = false;   // drop the connection once the queue is empty
  bool dead = false;                // remove now
  std::string http;                 // handshake bytes so far
  FrameParser parser{FrameParser::Side::Server, 1u << 20};
  std::deque<OutFrame> queue;
  std::size_t queued_bytes = 0;
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_dropped = 0;
  std::int64_t connected_ns = 0;
  std::int64_t last_rx_ns = 0;
  std::int64_t last_ping_ns = 0;
  std::int64_t closing_since_ns = 0;
};

Server::Server(const ServerOptions& options, Handler& handler) : options_(options), handler_(handler) {
  const std::string where = options_.bind_address + ":" + std::to_string(options_.port);
  in_addr addr{};
  const std::string host = options_.bind_address == "localhost" ? "127.0.0.1" : options_.bind_address;
  if (::inet_pton(AF_INET, host.c_str(), &addr) != 1) {
    throw std::runtime_error("WebSocket server: '" + options_.bind_address + "' is not an IPv4 address");
  }
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw std::runtime_error("WebSocket server: socket(): " + io::errno_text(errno));
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(options_.port);
  sa.sin_addr = addr;
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0 || ::listen(listen_fd_, 16) != 0) {
    const int err = errno;
    ::close(listen_fd_);
    throw std::runtime_error("WebSocket server: cannot listen on " + where + ": " + io::errno_text(err));
  }
  socklen_t len = sizeof sa;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&sa), &len);
  port_ = ntohs(sa.sin_port);
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) {
    ::close(listen_fd_);
    throw std::runtime_error("WebSocket server: eventfd(): " + io::errno_text(errno));
  }
  thread_ = std::thread([this] { run(); });
}

Server::~Server() {
  stop_.store(true);
  wake();
  if (thread_.joinable()) thread_.join();
  ::close(listen_fd_);
  ::close(wake_fd_);
}

void Server::wake() {
  const std::uint64_t one = 1;
  [[maybe_unused]] auto n = ::write(wake_fd_, &one, sizeof one);
}

bool Server::enqueue(Client& c, std::string head, std::shared_ptr<const std::string> body, bool droppable) {
  OutFrame f{std::move(head), std::move(body), 0, droppable};
  const std::size_t size = f.size();
  if (droppable) {
    // Make room by discarding the oldest droppable frames that have not started to go out.
    auto over = [&] {
      return c.queued_bytes + size > options_.queue_max_bytes || c.queue.size() + 1 > options_.queue_max_frames;
    };
    auto it = c.queue.begin();
    while (over() && it != c.queue.end()) {
      if (it->droppable && it->sent == 0) {
        c.queued_bytes -= it->size();
        it = c.queue.erase(it);
        ++c.frames_dropped;
        ++stats_.frames_dropped;
      } else {
        ++it;
      }
    }
    if (over()) {
      ++c.frames_dropped;
      ++stats_.frames_dropped;
      return false;
    }
  } else if (c.queued_bytes + size > 4 * options_.queue_max_bytes) {
    c.dead = true;  // cannot even keep up with protocol messages
    return false;
  }
  c.queued_bytes += size;
  c.queue.push_back(std::move(f));
  return true;
}

void Server::enqueue_control(Client& c, Opcode opcode, std::string payload) {
  std::string frame = encode_frame(opcode, payload);
  enqueue(c, std::move(frame), nullptr, false);
}

void Server::start_close(Client& c, std::uint16_t code, std::string_view reason) {
  if (!c.close_sent && c.state != Client::State::Handshake) {
    enqueue_control(c, Opcode::Close, close_payload(code, reason));
    c.close_sent = true;
  }
  if (c.state != Client::State::Closing) c.closing_since_ns = monotonic_now_ns();
  c.state = Client::State::Closing;
  c.close_after_flush = true;
}

bool Server::send(ClientId client, Opcode opcode, std::string prefix, std::shared_ptr<const std::string> body,
                  bool droppable) {
  std::lock_guard lock(mutex_);
  for (auto& c : clients_) {
    if (c->id != client) continue;
    if (c->state != Client::State::Open) return false;
    const std::size_t size = prefix.size() + (body ? body->size() : 0);
    std::string head = frame_header(opcode, size);
    head += prefix;
    const bool ok = enqueue(*c, std::move(head), std::move(body), droppable);
    wake();
    return ok;
  }
  return false;
}

bool Server::send_text(ClientId client, std::string text) {
  return send(client, Opcode::Text, std::move(text), nullptr, false);
}

void Server::close(ClientId client, std::uint16_t code, std::string_view reason) {
  std::lock_guard lock(mutex_);
  for (auto& c : clients_) {
    if (c->id == client) start_close(*c, code, reason);
  }
  wake();
}

ServerStats Server::stats() const {
  std::lock_guard lock(mutex_);
  ServerStats s = stats_;
  s.clients = static_cast<std::size_t>(
      std::count_if(clients_.begin(), clients_.end(), [](const auto& c) { return c->state == Client::State::Open; }));
  return s;
}

std::vector<ClientStats> Server::client_stats() const {
  std::lock_guard lock(mutex_);
  std::vector<ClientStats> out;
  for (const auto& c : clients_) {
    if (!c->opened) continue;
    out.push_back({c->id, c->peer, c->queued_bytes, c->queue.size(), c->frames_sent, c->frames_dropped});
  }
  return out;
}

void Server::accept_clients() {
  for (;;) {
    sockaddr_in sa{};
    socklen_t len = sizeof sa;
    const int fd = ::accept4(listen_fd_, reinterpret_cast<sockaddr*>(&sa), &len, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;  // EAGAIN (done) or a transient error
    ++stats_.accepted;
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    auto c = std::make_unique<Client>();
    c->id = next_id_++;
    c->fd = io::Fd(fd);
    char ip[INET_ADDRSTRLEN] = "?";
    ::inet_ntop(AF_INET, &sa.sin_addr, ip, sizeof ip);
    c->peer = std::string(ip) + ":" + std::to_string(ntohs(sa.sin_port));
    c->parser = FrameParser(FrameParser::Side::Server, options_.max_message_bytes);
    c->connected_ns = c->last_rx_ns = monotonic_now_ns();
    clients_.push_back(std::move(c));
  }
}

void Server::handle_frames(Client& c, std::vector<Event>& events) {
  while (auto m = c.parser.next()) {
    switch (m->opcode) {
      case Opcode::Ping:
        if (!c.close_sent) enqueue_control(c, Opcode::Pong, m->payload);
        break;
      case Opcode::Pong:
        break;
      case Opcode::Close:
        // Echo the peer's code (RFC 6455 section 5.5.1), then end the connection.
        if (!c.close_sent) {
          enqueue_control(c, Opcode::Close, m->close_code == 1005 ? std::string() : close_payload(m->close_code, ""));
          c.close_sent = true;
        }
        if (c.state != Client::State::Closing) c.closing_since_ns = monotonic_now_ns();
        c.state = Client::State::Closing;
        c.close_after_flush = true;
        return;
      default:
        ++stats_.messages_received;
        if (c.state == Client::State::Open) events.push_back({Event::Kind::Message, c.id, {}, std::move(*m)});
        break;
    }
  }
  if (c.parser.failed()) {
    ++stats_.protocol_errors;
    start_close(c, c.parser.error_code(), c.parser.error());
  }
}

void Server::read_client(Client& c, std::vector<Event>& events) {
  char buf[kReadChunk];
  for (;;) {
    const ssize_t n = ::recv(c.fd.get(), buf, sizeof buf, MSG_DONTWAIT);
    if (n == 0) {
      c.dead = true;  // peer closed the TCP connection
      return;
    }
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return;
      if (errno == EINTR) continue;
      c.dead = true;
      return;
    }
    c.last_rx_ns = monotonic_now_ns();
    const std::string_view data(buf, static_cast<std::size_t>(n));
    if (c.state == Client::State::Handshake) {
      c.http.append(data);
      const HandshakeParse h = parse_handshake(c.http);
      if (h.status == HandshakeParse::Status::NeedMore) continue;
      if (h.status == HandshakeParse::Status::Reject) {
        ++stats_.rejected;
        enqueue(c, reject_response(h.http_status, h.reason), nullptr, false);
        c.state = Client::State::Closing;
        c.closing_since_ns = c.last_rx_ns;
        c.close_after_flush = true;
        return;
      }
      const std::size_t open_now = static_cast<std::size_t>(std::count_if(
          clients_.begin(), clients_.end(), [](const auto& k) { return k->state == Client::State::Open; }));
      if (open_now >= options_.max_clients) {
        ++stats_.rejected;
        enqueue(c, reject_response(503, "too many clients"), nullptr, false);
        c.state = Client::State::Closing;
        c.closing_since_ns = c.last_rx_ns;
        c.close_after_flush = true;
        return;
      }
      const auto& offered = h.request.protocols;
      const bool offers = std::find(offered.begin(), offered.end(), options_.subprotocol) != offered.end();
      enqueue(c, accept_response(h.request, offers ? options_.subprotocol : std::string()), nullptr, false);
      c.state = Client::State::Open;
      c.opened = true;
      ++stats_.opened;
      events.push_back({Event::Kind::Open, c.id, c.peer, {}});
      const std::string rest = c.http.substr(h.consumed);
      c.http.clear();
      c.http.shrink_to_fit();
      if (!rest.empty()) {
        c.parser.feed(rest);
        handle_frames(c, events);
      }
      continue;
    }
    if (!c.opened) continue;  // an HTTP request we refused: whatever follows is ignored
    if (c.state == Client::State::Closing && c.close_sent && c.parser.failed()) continue;  // discard
    c.parser.feed(data);
    handle_frames(c, events);
  }
}

void Server::flush_client(Client& c) {
  while (!c.queue.empty()) {
    iovec iov[32];
    int n_iov = 0;
    for (auto it = c.queue.begin(); it != c.queue.end() && n_iov < 31; ++it) {
      std::size_t skip = it->sent;
      if (skip < it->head.size()) {
        iov[n_iov++] = {const_cast<char*>(it->head.data() + skip), it->head.size() - skip};
        skip = 0;
      } else {
        skip -= it->head.size();
      }
      if (it->body && skip < it->body->size()) {
        iov[n_iov++] = {const_cast<char*>(it->body->data() + skip), it->body->size() - skip};
      }
    }
    msghdr msg{};
    msg.msg_iov = iov;
    msg.msg_iovlen = static_cast<std::size_t>(n_iov);
    const ssize_t n = ::sendmsg(c.fd.get(), &msg, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return;
      if (errno == EINTR) continue;
      c.dead = true;
      return;
    }
    std::size_t left = static_cast<std::size_t>(n);
    stats_.bytes_sent += left;
    while (left > 0 && !c.queue.empty()) {
      OutFrame& f = c.queue.front();
      const std::size_t remaining = f.size() - f.sent;
      if (left < remaining) {
        f.sent += left;
        left = 0;
      } else {
        left -= remaining;
        c.queued_bytes -= f.size();
        c.queue.pop_front();
        ++c.frames_sent;
        ++stats_.frames_sent;
      }
    }
  }
  if (c.close_after_flush) c.dead = true;  // everything (the close frame or HTTP error) is out
}

void Server::check_timers(Client& c, std::int64_t now_ns) {
  switch (c.state) {
    case Client::State::Handshake:
      if (now_ns - c.connected_ns > seconds_ns(options_.handshake_timeout_s)) c.dead = true;
      break;
    case Client::State::Open:
      if (now_ns - c.last_rx_ns > seconds_ns(options_.idle_timeout_s)) {
        start_close(c, close_code::kGoingAway, "no traffic within the idle timeout");
      } else if (now_ns - c.last_rx_ns > seconds_ns(options_.ping_period_s) &&
                 now_ns - c.last_ping_ns > seconds_ns(options_.ping_period_s)) {
        enqueue_control(c, Opcode::Ping, "keepalive");
        c.last_ping_ns = now_ns;
      }
      break;
    case Client::State::Closing:
      if (now_ns - c.closing_since_ns > kCloseGraceNs) c.dead = true;
      break;
  }
}

void Server::run() {
  std::vector<pollfd> fds;
  std::vector<Event> events;
  while (!stop_.load()) {
    fds.clear();
    fds.push_back({listen_fd_, POLLIN, 0});
    fds.push_back({wake_fd_, POLLIN, 0});
    {
      std::lock_guard lock(mutex_);
      for (const auto& c : clients_) {
        short ev = POLLIN;
        if (!c->queue.empty()) ev = static_cast<short>(ev | POLLOUT);
        fds.push_back({c->fd.get(), ev, 0});
      }
    }
    ::poll(fds.data(), fds.size(), 100);
    if (fds[1].revents & POLLIN) {
      std::uint64_t v;
      [[maybe_unused]] auto n = ::read(wake_fd_, &v, sizeof v);
    }
    events.clear();
    {
      std::lock_guard lock(mutex_);
      const std::int64_t now = monotonic_now_ns();
      // Clients accepted during this pass have no pollfd yet; they are served from the next one.
      const std::size_t polled = fds.size() - 2;
      for (std::size_t i = 0; i < polled && i < clients_.size(); ++i) {
        Client& c = *clients_[i];
        const short re = fds[i + 2].revents;
        if (re & (POLLIN | POLLHUP | POLLERR)) read_client(c, events);
        check_timers(c, now);
      }
      for (auto& c : clients_) {
        if (!c->dead && !c->queue.empty()) flush_client(*c);
        if (!c->dead && c->queue.empty() && c->close_after_flush) c->dead = true;
      }
      if (fds[0].revents & POLLIN) accept_clients();
      for (auto it = clients_.begin(); it != clients_.end();) {
        if ((*it)->dead) {
          if ((*it)->opened) {
            ++stats_.closed;
            events.push_back({Event::Kind::Close, (*it)->id, {}, {}});
          }
          it = clients_.erase(it);
        } else {
          ++it;
        }
      }
    }
    for (auto& e : events) {
      switch (e.kind) {
        case Event::Kind::Open: handler_.on_open(e.client, e.peer); break;
        case Event::Kind::Message: handler_.on_message(e.client, e.message); break;
        case Event::Kind::Close: handler_.on_close(e.client); break;
      }
    }
  }
  // Shutting down: tell open clients, give the close frames a moment to go out.
  std::lock_guard lock(mutex_);
  for (auto& c : clients_) {
    if (c->state == Client::State::Open) start_close(*c, close_code::kGoingAway, "server shutting down");
    flush_client(*c);
  }
  clients_.clear();
}

}  // namespace flydar::ground::ws
