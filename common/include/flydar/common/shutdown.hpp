#pragma once
// Process shutdown on SIGINT/SIGTERM: install once in main, poll or wait anywhere.
#include <chrono>

namespace flydar::shutdown {

// Installs handlers for SIGINT and SIGTERM (idempotent); a second signal while shutting down
// restores the default action so a stuck process can still be interrupted.
void install();
bool requested();
// Requests shutdown from inside the process (as a signal would).
void request();
// Sleeps until shutdown is requested or `timeout` passes; returns requested().
bool wait_for(std::chrono::nanoseconds timeout);
// The signal that requested shutdown (0 if none or request() was used).
int signal_number();

}  // namespace flydar::shutdown
