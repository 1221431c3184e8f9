#pragma once
// Progress of long work on stderr: a redrawn bar on a terminal, a line every few seconds otherwise.
#include <cstdint>
#include <string>

namespace flydar {

class Progress {
 public:
  // total 0 = unknown (shows the count and rate only). quiet: print nothing.
  Progress(std::string label, std::uint64_t total, bool quiet = false);
  ~Progress();
  void update(std::uint64_t done, const std::string& note = "");
  void finish(const std::string& note = "");

 private:
  void draw(bool final_line, const std::string& note);
  std::string label_;
  std::uint64_t total_;
  std::uint64_t done_ = 0;
  bool quiet_;
  bool tty_;
  bool finished_ = false;
  std::int64_t start_ns_;
  std::int64_t last_draw_ns_ = 0;
};

}  // namespace flydar
