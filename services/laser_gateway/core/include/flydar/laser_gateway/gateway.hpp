#pragma once
// The laser gateway core: an RPLIDAR session (client.hpp) whose samples are timed from their index
// and batched (sample_stamper.hpp). The node owns the serial link and DDS; this class owns the
// protocol and the timing, given bytes and the time.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "flydar/common/config.hpp"
#include "flydar/laser_gateway/client.hpp"
#include "flydar/laser_gateway/sample_stamper.hpp"

namespace flydar::laser {

struct GatewayConfig {
  std::string device = "serial:///dev/ttyUSB0";  // device URL (serial path or serial:///dev/x[:baud])
  std::uint32_t baud = 256000;                    // RPLIDAR A3 default
  double reconnect_interval_s = 0.5;              // between attempts to reopen a vanished device
  float range_min_m = 0.15f;                      // device limits published with each batch, m
  float range_max_m = 25.0f;
  ClientConfig client;
  StamperConfig stamper;                          // sample_rate_hz 0: the device's GET_SAMPLERATE answer
};

// Reads the gateway's keys from `map` (flat keys; see laser_gateway.yaml) and calls map.finish().
void load_gateway_config(ConfigMap& map, GatewayConfig& config);

struct GatewayStats {
  ParserStats parser;
  ClientStats client;
  StamperStats stamper;
};

class LaserGateway {
 public:
  explicit LaserGateway(const GatewayConfig& config);

  // The link is open (again): starts a device session.
  void start(std::int64_t now_ns);
  void on_bytes(std::span<const std::uint8_t> bytes, std::int64_t now_ns);
  void poll(std::int64_t now_ns);
  // The link closed: publishes what is complete.
  void link_lost(std::int64_t now_ns);
  // Sends STOP and publishes what is complete (shutdown).
  void stop(std::int64_t now_ns);

  std::vector<std::uint8_t> take_tx() { return client_.take_tx(); }
  std::vector<LaserBatch> take_batches() { return stamper_.take_batches(); }
  std::vector<ClientEvent> take_events() { return client_.take_events(); }
  bool wants_reconnect() const { return client_.wants_reconnect(); }
  bool scanning() const { return client_.state() == ClientState::Scanning; }

  const GatewayConfig& config() const { return config_; }
  const RplidarClient& client() const { return client_; }
  const SampleStamper& stamper() const { return stamper_; }
  GatewayStats stats() const { return {client_.parser().stats(), client_.stats(), stamper_.stats()}; }

 private:
  void drain(std::int64_t now_ns);

  GatewayConfig config_;
  RplidarClient client_;
  SampleStamper stamper_;
};

}  // namespace flydar::laser
