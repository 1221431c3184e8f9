// Arbitrary baud rates (e.g. 256000 for RPLIDAR A3) through the Linux termios2 interface.
#include <asm/termbits.h>
#include <sys/ioctl.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>

namespace flydar::io {

bool set_custom_baud(int fd, std::uint32_t baud, std::string* error) {
  struct termios2 tio {};
  if (::ioctl(fd, TCGETS2, &tio) != 0) {
    if (error) *error = std::string("TCGETS2: ") + std::strerror(errno);
    return false;
  }
  tio.c_cflag &= ~static_cast<unsigned>(CBAUD);
  tio.c_cflag |= BOTHER;
  tio.c_ispeed = baud;
  tio.c_ospeed = baud;
  if (::ioctl(fd, TCSETS2, &tio) != 0) {
    if (error) *error = std::string("TCSETS2: ") + std::strerror(errno);
    return false;
  }
  return true;
}

}  // namespace flydar::io
