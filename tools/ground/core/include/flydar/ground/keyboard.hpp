#pragma once
// Single key presses from a terminal on stdin: non-canonical mode without echo for the object's
// life (restored on destruction, also after a signal ends the main loop). Inactive when stdin is
// not a terminal.
#include <optional>

#include <termios.h>

namespace flydar::ground {

class Keyboard {
 public:
  Keyboard();
  ~Keyboard();
  Keyboard(const Keyboard&) = delete;
  Keyboard& operator=(const Keyboard&) = delete;
  bool active() const { return active_; }
  // A key pressed since the last call, without waiting; nullopt if none (or inactive).
  std::optional<char> poll();

 private:
  bool active_ = false;
  termios saved_{};
};

}  // namespace flydar::ground
