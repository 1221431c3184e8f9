#pragma once
// RPLIDAR session: brings a device from any state to a running measurement stream and keeps it
// there. Transport-free and clock-free: the caller hands it received bytes and the time, and sends
// the bytes it asks for.
//
//   start ──> STOP, settle ──> GET_HEALTH ──> GET_INFO ──> [GET_SAMPLERATE] ──> SCAN / EXPRESS_SCAN
//                 ^                │ error status: RESET, settle, again                    │
//                 │                │ no answer: retry, then RESET, then ask for a reconnect│
//                 └──── silent for data_timeout_s (restart) <──── scanning <───────────────┘
//
// After `restarts_before_reconnect` restarts without data the session asks its owner to close and
// reopen the link (wants_reconnect()); the owner calls start() again once the link is back.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "flydar/laser_gateway/protocol.hpp"
#include "flydar/laser_gateway/response_parser.hpp"

namespace flydar::laser {

enum class ScanMode { Standard, Express, Ultra };

struct ClientConfig {
  ScanMode scan_mode = ScanMode::Ultra;  // ultra capsules: the only format fitting 16 kHz at 256000 baud
  std::uint8_t ultra_working_mode = 2;   // EXPRESS_SCAN working mode answered with ultra capsules (A3: 2 boost, 3 sensitivity)
  bool check_health = true;              // GET_HEALTH before scanning; error status -> RESET
  bool query_info = true;                // GET_INFO before scanning (model, firmware, serial into the log)
  bool query_sample_rate = false;        // GET_SAMPLERATE before scanning (sample_period_us() then set)
  double response_timeout_s = 0.5;       // wait for a descriptor / response
  double data_timeout_s = 0.5;           // scanning without a valid frame this long: restart
  double stop_settle_s = 0.01;           // after STOP, input is discarded this long (device needs >= 1 ms)
  double reset_settle_s = 1.0;           // after RESET (device reboots, prints a banner)
  int request_retries = 2;               // resends of an unanswered request before a RESET
  int restarts_before_reconnect = 2;     // silent restarts / failed resets before asking for a reconnect
};

const char* scan_mode_name(ScanMode mode);

enum class ClientState { Idle, Stopping, WaitHealth, Resetting, WaitInfo, WaitSampleRate, WaitScan, Scanning, NeedReconnect };
const char* state_name(ClientState state);

struct ClientEvent {
  enum class Level { Info, Warn, Error };
  Level level = Level::Info;
  std::string text;
};

struct ClientStats {
  std::uint64_t sessions = 0;            // start() calls
  std::uint64_t streams = 0;             // measurement streams started
  std::uint64_t timeouts = 0;            // unanswered requests
  std::uint64_t resets = 0;              // RESET requests sent
  std::uint64_t silent_restarts = 0;     // streams restarted after data_timeout_s of silence
  std::uint64_t reconnect_requests = 0;
  std::uint64_t health_errors = 0;       // health answers with error status
  std::uint64_t health_warnings = 0;
  std::uint64_t unexpected_responses = 0;
};

class RplidarClient {
 public:
  explicit RplidarClient(const ClientConfig& config = {});

  // The link is (re)open: start a session from scratch.
  void start(std::int64_t now_ns);
  // Bytes received at now_ns.
  void on_bytes(std::span<const std::uint8_t> bytes, std::int64_t now_ns);
  // Advances timers; call every few milliseconds.
  void poll(std::int64_t now_ns);
  // Stops the device (sends STOP) and goes idle, e.g. before the process exits.
  void stop();

  // Bytes to send, in order (moved out).
  std::vector<std::uint8_t> take_tx();
  std::vector<ClientEvent> take_events();
  // Decoded samples (moved out by the caller).
  std::vector<IndexedSample>& samples() { return parser_.samples(); }
  std::vector<StreamGap>& gaps() { return parser_.gaps(); }

  ClientState state() const { return state_; }
  bool wants_reconnect() const { return state_ == ClientState::NeedReconnect; }
  const ResponseParser& parser() const { return parser_; }
  const ClientStats& stats() const { return stats_; }
  const std::optional<DeviceInfo>& device_info() const { return info_; }
  const std::optional<DeviceHealth>& device_health() const { return health_; }
  const std::optional<SampleRate>& sample_rate() const { return sample_rate_; }
  // The device's sample period for the current scan mode, if it told us (GET_SAMPLERATE), us.
  std::optional<double> sample_period_us() const;
  // Time of the last valid measurement frame (or of the stream start), ns.
  std::int64_t last_data_ns() const { return last_data_ns_; }

 private:
  void enter(ClientState state, std::int64_t now_ns, double timeout_s);
  void send(const std::vector<std::uint8_t>& bytes) { tx_.insert(tx_.end(), bytes.begin(), bytes.end()); }
  void send_stop(std::int64_t now_ns);
  void send_reset(std::int64_t now_ns);
  void request_current(std::int64_t now_ns);
  void advance(std::int64_t now_ns);  // next step after a completed one
  void handle_response(const SingleResponse& r, std::int64_t now_ns);
  void on_timeout(std::int64_t now_ns);
  void event(ClientEvent::Level level, std::string text);

  ClientConfig config_;
  ResponseParser parser_;
  ClientState state_ = ClientState::Idle;
  std::int64_t deadline_ns_ = 0;
  int retries_ = 0;
  int failures_ = 0;             // resets or silent restarts without data in between
  bool health_checked_ = false;
  bool info_done_ = false;
  bool rate_done_ = false;
  std::uint64_t frames_seen_ = 0;
  std::uint64_t stream_seen_ = 0;
  std::int64_t last_data_ns_ = 0;
  std::vector<std::uint8_t> tx_;
  std::vector<ClientEvent> events_;
  std::optional<DeviceInfo> info_;
  std::optional<DeviceHealth> health_;
  std::optional<SampleRate> sample_rate_;
  ClientStats stats_;
};

}  // namespace flydar::laser
