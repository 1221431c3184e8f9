#include "flydar/common/io/serial.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>

namespace flydar::io {

// termios2 lives in a separate file: <asm/termbits.h> clashes with <termios.h>.
bool set_custom_baud(int fd, std::uint32_t baud, std::string* error);

namespace {
speed_t standard_speed(std::uint32_t baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    case 3000000: return B3000000;
    default: return 0;
  }
}
void set_error(std::string* error, const std::string& text) {
  if (error) *error = text;
}
}  // namespace

bool configure_serial(int fd, std::uint32_t baud, std::string* error) {
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    set_error(error, "tcgetattr: " + errno_text(errno));
    return false;
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB | PARENB);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  const speed_t sp = standard_speed(baud);
  if (sp != 0) {
    ::cfsetispeed(&tio, sp);
    ::cfsetospeed(&tio, sp);
  }
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) {
    set_error(error, "tcsetattr: " + errno_text(errno));
    return false;
  }
  if (sp == 0 && baud != 0) return set_custom_baud(fd, baud, error);
  return true;
}

std::optional<SerialPort> SerialPort::open(const std::string& path, std::uint32_t baud, std::string* error) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    set_error(error, "cannot open " + path + ": " + errno_text(errno));
    return std::nullopt;
  }
  Fd owned(fd);
  if (!configure_serial(fd, baud, error)) {
    if (error) *error = path + ": " + *error;
    return std::nullopt;
  }
  return SerialPort(std::move(owned), path);
}

void SerialPort::flush() { ::tcflush(fd_.get(), TCIOFLUSH); }

std::optional<PseudoTerminal> PseudoTerminal::create(std::string* error, const std::string& link_path) {
  const int m = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (m < 0) {
    set_error(error, "posix_openpt: " + errno_text(errno));
    return std::nullopt;
  }
  PseudoTerminal pty;
  pty.master_ = Fd(m);
  if (::grantpt(m) != 0 || ::unlockpt(m) != 0) {
    set_error(error, "grantpt/unlockpt: " + errno_text(errno));
    return std::nullopt;
  }
  char name[256];
  if (::ptsname_r(m, name, sizeof name) != 0) {
    set_error(error, "ptsname: " + errno_text(errno));
    return std::nullopt;
  }
  pty.slave_path_ = name;
  set_nonblocking(m);
  // Raw mode on the slave side so no line discipline rewrites device bytes (e.g. 0x0D, 0x11).
  const int s = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (s >= 0) {
    configure_serial(s, 0, nullptr);
    pty.keep_slave_ = Fd(s);
  }
  if (!link_path.empty()) {
    std::error_code ec;
    std::filesystem::remove(link_path, ec);
    std::filesystem::create_symlink(name, link_path, ec);
    if (ec) {
      set_error(error, "cannot create symlink " + link_path + ": " + ec.message());
      return std::nullopt;
    }
    pty.link_path_ = link_path;
  }
  return pty;
}

PseudoTerminal::~PseudoTerminal() {
  if (!link_path_.empty() && master_.valid()) {
    std::error_code ec;
    // Only remove the link if it still points at our slave (a newer pty may own it now).
    if (std::filesystem::read_symlink(link_path_, ec) == slave_path_) std::filesystem::remove(link_path_, ec);
  }
}

}  // namespace flydar::io
