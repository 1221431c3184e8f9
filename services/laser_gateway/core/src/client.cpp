#include "flydar/laser_gateway/client.hpp"

#include <utility>

#include "flydar/common/time.hpp"

namespace flydar::laser {

const char* scan_mode_name(ScanMode mode) {
  switch (mode) {
    case ScanMode::Standard: return "standard";
    case ScanMode::Express: return "express";
    case ScanMode::Ultra: return "ultra";
  }
  return "?";
}

const char* state_name(ClientState state) {
  switch (state) {
    case ClientState::Idle: return "idle";
    case ClientState::Stopping: return "stopping";
    case ClientState::WaitHealth: return "waiting for health";
    case ClientState::Resetting: return "resetting";
    case ClientState::WaitInfo: return "waiting for device info";
    case ClientState::WaitSampleRate: return "waiting for sample rate";
    case ClientState::WaitScan: return "waiting for the scan to start";
    case ClientState::Scanning: return "scanning";
    case ClientState::NeedReconnect: return "needs a reconnect";
  }
  return "?";
}

RplidarClient::RplidarClient(const ClientConfig& config) : config_(config) {}

void RplidarClient::event(ClientEvent::Level level, std::string text) { events_.push_back({level, std::move(text)}); }

std::vector<std::uint8_t> RplidarClient::take_tx() { return std::exchange(tx_, {}); }
std::vector<ClientEvent> RplidarClient::take_events() { return std::exchange(events_, {}); }

std::optional<double> RplidarClient::sample_period_us() const {
  if (!sample_rate_) return std::nullopt;
  const std::uint16_t us = config_.scan_mode == ScanMode::Standard ? sample_rate_->standard_us : sample_rate_->express_us;
  if (us == 0) return std::nullopt;
  return static_cast<double>(us);
}

void RplidarClient::enter(ClientState state, std::int64_t now_ns, double timeout_s) {
  state_ = state;
  deadline_ns_ = now_ns + s_to_ns(timeout_s);
}

void RplidarClient::start(std::int64_t now_ns) {
  ++stats_.sessions;
  parser_.reset();
  health_checked_ = info_done_ = rate_done_ = false;
  retries_ = 0;
  failures_ = 0;
  send_stop(now_ns);
}

void RplidarClient::stop() {
  send(encode_request(Command::Stop));
  parser_.reset();
  state_ = ClientState::Idle;
}

void RplidarClient::send_stop(std::int64_t now_ns) {
  send(encode_request(Command::Stop));
  enter(ClientState::Stopping, now_ns, config_.stop_settle_s);
}

void RplidarClient::send_reset(std::int64_t now_ns) {
  ++stats_.resets;
  health_checked_ = false;
  retries_ = 0;
  send(encode_request(Command::Reset));
  enter(ClientState::Resetting, now_ns, config_.reset_settle_s);
}

void RplidarClient::request_current(std::int64_t now_ns) {
  switch (state_) {
    case ClientState::WaitHealth: send(encode_request(Command::GetHealth)); break;
    case ClientState::WaitInfo: send(encode_request(Command::GetInfo)); break;
    case ClientState::WaitSampleRate: send(encode_request(Command::GetSampleRate)); break;
    case ClientState::WaitScan:
      switch (config_.scan_mode) {
        case ScanMode::Standard: send(encode_request(Command::Scan)); break;
        case ScanMode::Express: send(encode_express_scan(0)); break;
        case ScanMode::Ultra: send(encode_express_scan(config_.ultra_working_mode)); break;
      }
      break;
    default: return;
  }
  deadline_ns_ = now_ns + s_to_ns(config_.response_timeout_s);
}

void RplidarClient::advance(std::int64_t now_ns) {
  ClientState next = ClientState::WaitScan;
  if (config_.check_health && !health_checked_) {
    next = ClientState::WaitHealth;
  } else if (config_.query_info && !info_done_) {
    next = ClientState::WaitInfo;
  } else if (config_.query_sample_rate && !rate_done_) {
    next = ClientState::WaitSampleRate;
  }
  state_ = next;
  request_current(now_ns);
}

void RplidarClient::on_bytes(std::span<const std::uint8_t> bytes, std::int64_t now_ns) {
  if (state_ == ClientState::Idle || state_ == ClientState::NeedReconnect || state_ == ClientState::Stopping ||
      state_ == ClientState::Resetting) {
    return;  // not listening: a stopped stream's tail or a reset banner
  }
  parser_.feed(bytes);
  for (const SingleResponse& r : parser_.responses()) handle_response(r, now_ns);
  parser_.responses().clear();

  if (parser_.stream_number() != stream_seen_ && parser_.stream_format()) {
    stream_seen_ = parser_.stream_number();
    ++stats_.streams;
    if (state_ == ClientState::WaitScan || state_ == ClientState::Scanning) {
      event(ClientEvent::Level::Info, std::string("scanning: ") + format_name(*parser_.stream_format()) +
                                          " frames, " + std::to_string(samples_per_frame(*parser_.stream_format())) +
                                          " samples each");
      state_ = ClientState::Scanning;
      last_data_ns_ = now_ns;
      retries_ = 0;
    }
  }
  if (parser_.frames() != frames_seen_) {
    frames_seen_ = parser_.frames();
    if (state_ == ClientState::Scanning) {
      last_data_ns_ = now_ns;
      failures_ = 0;
    }
  }
  if (state_ == ClientState::Scanning) {
    deadline_ns_ = last_data_ns_ + s_to_ns(config_.data_timeout_s);
  } else {
    parser_.samples().clear();  // only a stream we asked for is passed on
    parser_.gaps().clear();
  }
}

void RplidarClient::handle_response(const SingleResponse& r, std::int64_t now_ns) {
  const auto type = static_cast<AnswerType>(r.type);
  if (state_ == ClientState::WaitHealth && type == AnswerType::DeviceHealth) {
    const auto h = parse_device_health(r.payload);
    if (!h) {
      ++stats_.unexpected_responses;
      return;
    }
    health_ = h;
    if (h->status == HealthStatus::Error) {
      ++stats_.health_errors;
      ++failures_;
      event(ClientEvent::Level::Error, "device reports an error (code " + std::to_string(h->error_code) + ")");
      if (failures_ > config_.restarts_before_reconnect) {
        ++stats_.reconnect_requests;
        state_ = ClientState::NeedReconnect;
      } else {
        send_reset(now_ns);
      }
      return;
    }
    if (h->status == HealthStatus::Warning) {
      ++stats_.health_warnings;
      event(ClientEvent::Level::Warn, "device reports a warning (code " + std::to_string(h->error_code) + ")");
    }
    health_checked_ = true;
  } else if (state_ == ClientState::WaitInfo && type == AnswerType::DeviceInfo) {
    info_ = parse_device_info(r.payload);
    if (!info_) {
      ++stats_.unexpected_responses;
      return;
    }
    info_done_ = true;
    event(ClientEvent::Level::Info, "device: " + info_->describe());
  } else if (state_ == ClientState::WaitSampleRate && type == AnswerType::SampleRate) {
    sample_rate_ = parse_sample_rate(r.payload);
    if (!sample_rate_) {
      ++stats_.unexpected_responses;
      return;
    }
    rate_done_ = true;
    event(ClientEvent::Level::Info, "device sample time: standard " + std::to_string(sample_rate_->standard_us) +
                                        " us, express " + std::to_string(sample_rate_->express_us) + " us");
  } else {
    ++stats_.unexpected_responses;
    return;
  }
  retries_ = 0;
  advance(now_ns);
}

void RplidarClient::on_timeout(std::int64_t now_ns) {
  switch (state_) {
    case ClientState::Stopping:
    case ClientState::Resetting:
      parser_.reset();
      advance(now_ns);
      return;
    case ClientState::WaitHealth:
    case ClientState::WaitInfo:
    case ClientState::WaitSampleRate:
    case ClientState::WaitScan:
      ++stats_.timeouts;
      if (retries_ < config_.request_retries) {
        ++retries_;
        event(ClientEvent::Level::Warn, std::string("no answer while ") + state_name(state_) + ", retrying");
        send_stop(now_ns);  // the device may still be streaming: stop it, then ask again
        return;
      }
      retries_ = 0;
      if (state_ == ClientState::WaitInfo || state_ == ClientState::WaitSampleRate) {
        // Optional queries: a device without them can still scan.
        event(ClientEvent::Level::Warn, std::string("device never answered while ") + state_name(state_) +
                                            "; going on without it");
        (state_ == ClientState::WaitInfo ? info_done_ : rate_done_) = true;
        send_stop(now_ns);
        return;
      }
      ++failures_;
      break;
    case ClientState::Scanning:
      ++stats_.silent_restarts;
      ++failures_;
      health_checked_ = false;
      event(ClientEvent::Level::Warn, "no valid data for " + std::to_string(config_.data_timeout_s) + " s; restarting the scan");
      if (failures_ <= config_.restarts_before_reconnect) {
        parser_.reset();
        send_stop(now_ns);
        return;
      }
      break;
    case ClientState::Idle:
    case ClientState::NeedReconnect: return;
  }
  if (failures_ > config_.restarts_before_reconnect) {
    ++stats_.reconnect_requests;
    event(ClientEvent::Level::Error, "device does not answer; asking for a reconnect");
    state_ = ClientState::NeedReconnect;
    return;
  }
  event(ClientEvent::Level::Warn, "device does not answer; resetting it");
  send_reset(now_ns);
}

void RplidarClient::poll(std::int64_t now_ns) {
  if (state_ == ClientState::Idle || state_ == ClientState::NeedReconnect) return;
  if (now_ns >= deadline_ns_) on_timeout(now_ns);
}

}  // namespace flydar::laser
