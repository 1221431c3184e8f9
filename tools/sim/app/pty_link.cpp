#include "pty_link.hpp"

#include <spdlog/spdlog.h>

namespace flydar::sim::app {

PtyLink::PtyLink(std::string name, std::string link_path, std::uint32_t baud, bool fast)
    : name_(std::move(name)), link_path_(std::move(link_path)), fast_(fast), pacer_(fast ? 0 : baud, 1 << 20) {}

bool PtyLink::open(std::string* error) {
  pty_ = io::PseudoTerminal::create(error, link_path_);
  return pty_.has_value();
}

void PtyLink::unplug() {
  pty_.reset();
  std::vector<std::uint8_t> lost;
  pacer_.pop_due(INT64_MAX, lost);  // bytes in flight are lost with the line
  dropped_ += lost.size();
}

void PtyLink::push(std::int64_t t_ns, std::span<const std::uint8_t> bytes) {
  if (!pty_) {
    dropped_ += bytes.size();
    return;
  }
  pacer_.push(t_ns, bytes);
}

void PtyLink::write(std::span<const std::uint8_t> bytes) {
  if (bytes.empty() || !pty_) return;
  // Real time: a serial line does not wait for a reader; what the kernel buffer cannot take is lost.
  const io::IoResult r = pty_->write(bytes, fast_ ? 1000 : 0);
  written_ += r.count;
  dropped_ += bytes.size() - r.count;
  if (r.status == io::IoStatus::Error) spdlog::warn("{}: {}", name_, r.message);
}

void PtyLink::service(std::int64_t now_ns) {
  std::vector<std::uint8_t> due;
  pacer_.pop_due(fast_ ? INT64_MAX : now_ns, due);
  write(due);
}

std::vector<std::uint8_t> PtyLink::read() {
  std::vector<std::uint8_t> out;
  if (!pty_) return out;
  std::uint8_t buf[512];
  for (;;) {
    const io::IoResult r = pty_->read(buf, 0);
    if (!r.ok()) break;
    out.insert(out.end(), buf, buf + r.count);
  }
  return out;
}

}  // namespace flydar::sim::app
