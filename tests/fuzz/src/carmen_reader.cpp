// Fuzz harness: CARMEN log reader, line parser and the zlib file reader (plain or gzip input).
#include <sys/mman.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

#include "flydar/carmen/reader.hpp"
#include "flydar/fuzz/targets.hpp"

namespace flydar::fuzz {

void carmen_reader(Input data) {
  const std::string text(data.begin(), data.end());
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    (void)carmen::parse_laser_line(line);
    (void)carmen::parse_stamp_ns(line);
    start = end + 1;
  }

  // The file reader, on an in-memory file.
  const int fd = memfd_create("carmen-fuzz", 0);
  if (fd < 0) return;
  std::size_t off = 0;
  while (off < data.size()) {
    const ssize_t n = write(fd, data.data() + off, data.size() - off);
    if (n <= 0) break;
    off += static_cast<std::size_t>(n);
  }
  try {
    carmen::Reader reader("/proc/self/fd/" + std::to_string(fd));
    carmen::LaserRecord record;
    while (reader.next(record)) (void)reader.progress();
  } catch (const std::runtime_error&) {
    // cannot open: a documented error
  }
  close(fd);
}

}  // namespace flydar::fuzz
