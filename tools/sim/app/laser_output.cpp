#include "laser_output.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <iostream>

#include "flydar/common/time.hpp"

namespace flydar::sim::app {

LaserOutput::LaserOutput(const AppConfig& config, std::int64_t start_ns)
    : cfg_(config), start_ns_(start_ns), device_(config.rplidar, config.sim.laser.rate_hz) {
  std::sort(cfg_.output.laser_unplug_at_s.begin(), cfg_.output.laser_unplug_at_s.end());
  if (cfg_.output.laser == "pty") {
    link_ = std::make_unique<PtyLink>("laser pty", cfg_.output.laser_link, cfg_.rplidar.baud, cfg_.output.fast);
    std::string err;
    if (!link_->open(&err)) throw std::runtime_error("--laser pty: " + err);
    std::cout << "laser-pty: " << link_->device_path() << std::endl;
    return;
  }
  file_ = std::fopen(cfg_.output.laser.c_str(), "wb");
  if (!file_) throw std::runtime_error("--laser " + cfg_.output.laser + ": cannot be created");
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
  // No host: the stream is what the device sends after a scan request at the start.
  device_.start_scan(scan_mode_id(cfg_.output.laser_mode), start_ns_);
}

LaserOutput::~LaserOutput() {
  if (file_) std::fclose(file_);
}

void LaserOutput::forward_output() {
  for (auto& chunk : device_.take_output()) {
    if (link_) {
      link_->push(chunk.t_ns, chunk.bytes);
    } else if (file_) {
      file_bytes_ += std::fwrite(chunk.bytes.data(), 1, chunk.bytes.size(), file_);
    }
  }
}

void LaserOutput::on_laser(const LaserSample& s) {
  if (link_ && !link_->is_open()) return;  // unplugged: the device is off
  device_.on_sample(s);
  forward_output();
}

void LaserOutput::service(std::int64_t now_ns) {
  if (!link_) return;
  const auto& unplug = cfg_.output.laser_unplug_at_s;
  if (link_->is_open() && next_unplug_ < unplug.size() && now_ns >= start_ns_ + s_to_ns(unplug[next_unplug_])) {
    ++next_unplug_;
    ++unplugs_;
    link_->unplug();
    device_ = rplidar::Device(cfg_.rplidar, cfg_.sim.laser.rate_hz);  // power lost: back to idle
    replug_at_ns_ = now_ns + s_to_ns(cfg_.output.laser_unplug_for_s);
    spdlog::info("laser unplugged for {} s", cfg_.output.laser_unplug_for_s);
    return;
  }
  if (!link_->is_open()) {
    if (now_ns < replug_at_ns_) return;
    std::string err;
    if (!link_->open(&err)) throw std::runtime_error("laser pty: " + err);
    std::cout << "laser-pty: " << link_->device_path() << std::endl;
    spdlog::info("laser plugged in again at {}", link_->device_path());
  }
  const auto request = link_->read();
  if (!request.empty()) device_.receive(request, now_ns);
  device_.advance(now_ns);
  forward_output();
  link_->service(now_ns);
}

void LaserOutput::finish(std::int64_t now_ns) {
  if (link_) link_->service(now_ns);
  if (file_ && std::fclose(file_) != 0) spdlog::error("{}: write failed", cfg_.output.laser);
  file_ = nullptr;
}

std::string LaserOutput::summary() const {
  const auto& st = device_.stats();
  std::string s = "laser: " + std::to_string(st.samples_sent) + " samples sent, " + std::to_string(st.requests) +
                  " requests (" + std::to_string(st.bad_requests) + " bad), " + std::to_string(st.encoding_losses) +
                  " encoding losses";
  if (link_) {
    s += ", " + std::to_string(link_->bytes_written()) + " bytes written, " + std::to_string(link_->bytes_dropped()) +
         " dropped, " + std::to_string(unplugs_) + " unplugs";
  } else {
    s += ", " + std::to_string(file_bytes_) + " bytes to " + cfg_.output.laser;
  }
  return s;
}

}  // namespace flydar::sim::app
