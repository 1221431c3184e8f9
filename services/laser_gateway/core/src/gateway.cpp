#include "flydar/laser_gateway/gateway.hpp"

namespace flydar::laser {

void load_gateway_config(ConfigMap& map, GatewayConfig& c) {
  map.get("device", c.device);
  map.get("baud", c.baud, 1200u, 4000000u);
  map.get("reconnect_interval_s", c.reconnect_interval_s, 0.01, 60.0);
  map.get("range_min_m", c.range_min_m, 0.0f, 100.0f);
  map.get("range_max_m", c.range_max_m, 0.0f, 1000.0f);
  if (c.range_max_m <= c.range_min_m) map.fail("range_max_m", "must be larger than range_min_m");

  ClientConfig& k = c.client;
  map.get_enum("scan_mode", k.scan_mode,
               {{"standard", ScanMode::Standard}, {"express", ScanMode::Express}, {"ultra", ScanMode::Ultra}});
  int working_mode = k.ultra_working_mode;
  map.get("ultra_working_mode", working_mode, 1, 255);
  k.ultra_working_mode = static_cast<std::uint8_t>(working_mode);
  map.get("check_health", k.check_health);
  map.get("query_info", k.query_info);
  map.get("query_sample_rate", k.query_sample_rate);
  map.get("response_timeout_s", k.response_timeout_s, 0.001, 60.0);
  map.get("data_timeout_s", k.data_timeout_s, 0.001, 60.0);
  map.get("stop_settle_s", k.stop_settle_s, 0.0, 10.0);
  map.get("reset_settle_s", k.reset_settle_s, 0.0, 60.0);
  map.get("request_retries", k.request_retries, 0, 100);
  map.get("restarts_before_reconnect", k.restarts_before_reconnect, 0, 100);

  StamperConfig& s = c.stamper;
  map.get("sample_rate_hz", s.sample_rate_hz, 0.0, 1e6);
  std::uint32_t batch = static_cast<std::uint32_t>(s.batch_samples);
  map.get("batch_samples", batch, 1u, 100000u);
  s.batch_samples = batch;
  map.get("max_batch_delay_s", s.max_batch_delay_s, 0.0, 10.0);
  map.get("min_latency_s", s.min_latency_s, -1.0, 1.0);
  map.get("clock_bucket_s", s.clock_bucket_s, 0.01, 60.0);
  map.get("clock_window_buckets", s.clock_window_buckets, 2, 10000);
  if (s.sample_rate_hz == 0.0 && !k.query_sample_rate) {
    map.fail("sample_rate_hz", "is 0 (ask the device) but query_sample_rate is false");
  }
  map.finish();
  s.baud = c.baud;
}

LaserGateway::LaserGateway(const GatewayConfig& config)
    : config_(config), client_(config.client), stamper_(config.stamper) {
  config_.stamper.baud = config_.baud;
}

void LaserGateway::start(std::int64_t now_ns) {
  client_.start(now_ns);
  drain(now_ns);
}

void LaserGateway::on_bytes(std::span<const std::uint8_t> bytes, std::int64_t now_ns) {
  client_.on_bytes(bytes, now_ns);
  drain(now_ns);
}

void LaserGateway::poll(std::int64_t now_ns) {
  client_.poll(now_ns);
  drain(now_ns);
  stamper_.poll(now_ns);
}

void LaserGateway::link_lost(std::int64_t now_ns) {
  drain(now_ns);
  stamper_.flush();
}

void LaserGateway::stop(std::int64_t now_ns) {
  client_.stop();
  drain(now_ns);
  stamper_.flush();
}

void LaserGateway::drain(std::int64_t now_ns) {
  const ResponseParser& parser = client_.parser();
  auto begin = [&](std::uint64_t stream) {
    if (config_.stamper.sample_rate_hz <= 0.0) {
      if (const auto us = client_.sample_period_us()) stamper_.set_sample_rate_hz(1e6 / *us);
    }
    stamper_.begin_stream(stream, parser.stream_format().value_or(FrameFormat::CapsuleUltra));
  };
  // Samples and gaps in the order the parser found them (a gap decides whether the samples after
  // it wait for a timing check).
  auto& samples = client_.samples();
  auto& gaps = client_.gaps();
  std::size_t g = 0;
  for (std::size_t i = 0; i <= samples.size(); ++i) {
    for (; g < gaps.size() && gaps[g].position == i; ++g) {
      if (stamper_.stream() != gaps[g].stream) begin(gaps[g].stream);
      stamper_.gap(gaps[g]);
    }
    if (i == samples.size()) break;
    if (stamper_.stream() != samples[i].stream) begin(samples[i].stream);
    stamper_.add(samples[i]);
  }
  gaps.clear();
  samples.clear();
  if (client_.state() == ClientState::Scanning && parser.stream_format()) {
    if (stamper_.stream() != parser.stream_number()) begin(parser.stream_number());
    stamper_.acquired(parser.acquired(), now_ns);
  }
}

}  // namespace flydar::laser
