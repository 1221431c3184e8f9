#include "link.hpp"

#include <chrono>
#include <thread>

#include "flydar/common/time.hpp"

namespace flydar::laser {

GatewayLink::GatewayLink(LaserGateway& gateway, std::string path, std::uint32_t baud, double reconnect_interval_s,
                         double read_pause_s)
    : gateway_(gateway), path_(std::move(path)), baud_(baud),
      reconnect_interval_ns_(s_to_ns(reconnect_interval_s)), read_pause_ns_(s_to_ns(read_pause_s)), buf_(4096) {}

std::vector<std::string> GatewayLink::take_messages() { return std::exchange(messages_, {}); }

void GatewayLink::try_open(std::int64_t now_ns) {
  if (now_ns < next_attempt_ns_) return;
  std::string error;
  auto port = io::SerialPort::open(path_, baud_, &error);
  if (!port) {
    if (error != last_open_error_) messages_.push_back("waiting for the device: " + error);
    last_open_error_ = error;
    next_attempt_ns_ = now_ns + reconnect_interval_ns_;
    return;
  }
  last_open_error_.clear();
  port->flush();
  port_ = std::move(port);
  ++opens_;
  messages_.push_back("opened " + path_ + " at " + std::to_string(baud_) + " baud");
  gateway_.start(now_ns);
}

void GatewayLink::lose(std::int64_t now_ns, const std::string& why) {
  messages_.push_back("lost " + path_ + ": " + why);
  port_.reset();
  ++losses_;
  gateway_.link_lost(now_ns);
  next_attempt_ns_ = now_ns + reconnect_interval_ns_;
}

void GatewayLink::step(int wait_ms) {
  std::int64_t now = host_now_ns();
  if (!port_) {
    try_open(now);
    if (!port_) {
      gateway_.poll(now);
      // No descriptor to wait on: sleep out the wait instead of spinning until the next attempt.
      if (wait_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms));
      return;
    }
  }
  const auto tx = gateway_.take_tx();
  if (!tx.empty()) {
    const auto w = port_->write(tx, 200);
    if (w.status == io::IoStatus::Closed || w.status == io::IoStatus::Error) {
      lose(now, w.message);
      return;
    }
  }
  const auto r = port_->read(buf_, wait_ms);
  now = host_now_ns();
  if (r.ok()) {
    gateway_.on_bytes(std::span(buf_.data(), r.count), now);
    if (r.count < buf_.size() && read_pause_ns_ > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(read_pause_ns_));
  } else if (r.status == io::IoStatus::Closed || r.status == io::IoStatus::Error) {
    lose(now, r.message.empty() ? "closed" : r.message);
    return;
  }
  gateway_.poll(now);
  if (gateway_.wants_reconnect()) lose(now, "the device does not answer; reopening it");
}

void GatewayLink::close() {
  if (!port_) return;
  gateway_.stop(host_now_ns());
  const auto tx = gateway_.take_tx();
  if (!tx.empty()) port_->write(tx, 100);
  port_.reset();
}

}  // namespace flydar::laser
