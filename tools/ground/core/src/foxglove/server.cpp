#include "flydar/ground/foxglove/server.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

namespace flydar::ground::foxglove {

Server::Server(const ws::ServerOptions& options, std::string name) : name_(std::move(name)) {
  // Distinguishes a reconnection to this server instance from one to a restarted server.
  session_id_ = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
  ws::ServerOptions o = options;
  o.subprotocol = std::string(kSubprotocol);
  socket_ = std::make_unique<ws::Server>(o, static_cast<ws::Handler&>(*this));
}

Server::~Server() { socket_.reset(); }

ChannelId Server::add_channel(const ChannelSpec& spec) {
  Channel c;
  std::vector<ws::ClientId> connected;
  {
    std::lock_guard lock(mutex_);
    c.id = static_cast<ChannelId>(channels_.size() + 1);
    c.topic = spec.topic;
    c.encoding = "json";
    c.schema_name = spec.schema_name;
    c.schema = spec.schema;
    c.schema_encoding = "jsonschema";
    channels_.push_back(c);
    latched_channel_[c.id] = spec.latched;
    for (const auto& [id, state] : clients_) connected.push_back(id);
  }
  const std::string text = advertise_json({c});
  for (auto id : connected) socket_->send_text(id, text);
  return c.id;
}

bool Server::has_subscribers(ChannelId channel) const {
  std::lock_guard lock(mutex_);
  for (const auto& [id, state] : clients_) {
    for (const auto& [sub, ch] : state.subscriptions) {
      if (ch == channel) return true;
    }
  }
  return false;
}

void Server::publish(ChannelId channel, std::uint64_t timestamp_ns, const std::function<std::string()>& make_payload) {
  std::vector<std::pair<ws::ClientId, SubscriptionId>> targets;
  bool latched = false;
  {
    std::lock_guard lock(mutex_);
    const auto l = latched_channel_.find(channel);
    if (l == latched_channel_.end()) return;
    latched = l->second;
    for (const auto& [id, state] : clients_) {
      for (const auto& [sub, ch] : state.subscriptions) {
        if (ch == channel) targets.emplace_back(id, sub);
      }
    }
  }
  if (targets.empty() && !latched) return;
  auto payload = std::make_shared<const std::string>(make_payload());
  {
    std::lock_guard lock(mutex_);
    if (latched) latched_[channel] = {timestamp_ns, payload};
    if (!targets.empty()) ++counters_.messages_published;
    counters_.messages_queued += targets.size();
  }
  for (const auto& [client, sub] : targets) {
    socket_->send(client, ws::Opcode::Binary, message_data_prefix(sub, timestamp_ns), payload, true);
  }
}

std::size_t Server::clients() const {
  std::lock_guard lock(mutex_);
  return clients_.size();
}

ServerCounters Server::counters() const {
  ServerCounters c;
  {
    std::lock_guard lock(mutex_);
    c = counters_;
  }
  c.socket = socket_->stats();
  return c;
}

void Server::send_status(ws::ClientId client, StatusLevel level, const std::string& text) {
  socket_->send_text(client, status_json(level, text));
}

void Server::on_open(ws::ClientId client, const std::string& peer) {
  std::vector<Channel> channels;
  {
    std::lock_guard lock(mutex_);
    clients_[client] = {};
    channels = channels_;
  }
  spdlog::info("foxglove: client {} connected from {}", client, peer);
  socket_->send_text(client, server_info_json(name_, session_id_));
  if (!channels.empty()) socket_->send_text(client, advertise_json(channels));
}

void Server::on_close(ws::ClientId client) {
  std::lock_guard lock(mutex_);
  clients_.erase(client);
  spdlog::info("foxglove: client {} disconnected", client);
}

void Server::on_message(ws::ClientId client, const ws::Message& message) {
  if (message.opcode != ws::Opcode::Text) {
    {
      std::lock_guard lock(mutex_);
      ++counters_.rejected_requests;
    }
    send_status(client, StatusLevel::Error, "binary client messages are not supported (no clientPublish capability)");
    return;
  }
  const ClientMessage m = parse_client_message(message.payload);
  std::vector<std::string> errors;
  std::vector<std::pair<SubscriptionId, Latched>> replay;
  {
    std::lock_guard lock(mutex_);
    auto it = clients_.find(client);
    if (it == clients_.end()) return;
    auto& subs = it->second.subscriptions;
    if (const auto* s = std::get_if<Subscribe>(&m)) {
      for (const auto& [id, channel] : s->subscriptions) {
        if (channel == 0 || channel > channels_.size()) {
          errors.push_back("subscribe: unknown channel " + std::to_string(channel));
        } else if (subs.count(id)) {
          errors.push_back("subscribe: subscription id " + std::to_string(id) + " is already in use");
        } else {
          subs[id] = channel;
          const auto l = latched_.find(channel);
          if (l != latched_.end()) replay.emplace_back(id, l->second);
        }
      }
    } else if (const auto* u = std::get_if<Unsubscribe>(&m)) {
      for (auto id : u->ids) {
        if (!subs.erase(id)) errors.push_back("unsubscribe: no subscription " + std::to_string(id));
      }
    } else if (const auto* op = std::get_if<UnsupportedOp>(&m)) {
      errors.push_back("unsupported op '" + op->op + "'");
    } else {
      errors.push_back("malformed request: " + std::get<Malformed>(m).what);
    }
    counters_.rejected_requests += errors.size();
  }
  for (const auto& e : errors) send_status(client, StatusLevel::Warning, e);
  for (const auto& [sub, last] : replay) {
    socket_->send(client, ws::Opcode::Binary, message_data_prefix(sub, last.timestamp_ns), last.payload, true);
  }
}

}  // namespace flydar::ground::foxglove
