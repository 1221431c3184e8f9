#include "flydar/common/shutdown.hpp"

#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <fcntl.h>

namespace flydar::shutdown {
namespace {
std::atomic<bool> g_requested{false};
std::atomic<int> g_signal{0};
int g_pipe[2] = {-1, -1};  // self-pipe: handlers write a byte, waiters poll it

void handler(int sig) {
  if (g_requested.exchange(true)) {
    std::signal(sig, SIG_DFL);
  }
  g_signal.store(sig);
  if (g_pipe[1] >= 0) {
    const char c = 1;
    [[maybe_unused]] auto n = ::write(g_pipe[1], &c, 1);
  }
}
}  // namespace

void install() {
  static std::atomic<bool> installed{false};
  if (installed.exchange(true)) return;
  if (::pipe2(g_pipe, O_CLOEXEC | O_NONBLOCK) != 0) {
    g_pipe[0] = g_pipe[1] = -1;
  }
  struct sigaction sa{};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);  // a closed socket or pty is an error return, not a death
}

bool requested() { return g_requested.load(); }

void request() {
  g_requested.store(true);
  if (g_pipe[1] >= 0) {
    const char c = 1;
    [[maybe_unused]] auto n = ::write(g_pipe[1], &c, 1);
  }
}

int signal_number() { return g_signal.load(); }

bool wait_for(std::chrono::nanoseconds timeout) {
  if (requested()) return true;
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count();
  if (g_pipe[0] >= 0) {
    pollfd p{g_pipe[0], POLLIN, 0};
    ::poll(&p, 1, static_cast<int>(ms));
  } else {
    ::usleep(static_cast<useconds_t>(ms * 1000));
  }
  return requested();
}

}  // namespace flydar::shutdown
