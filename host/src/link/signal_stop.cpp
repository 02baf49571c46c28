// SignalStop: SIGINT/SIGTERM handlers that only set a lock-free flag.
#include "tendril/link/signal_stop.hpp"

#include <signal.h>

#include <cerrno>

#include "tendril/link/link_error.hpp"

namespace tendril::link {

namespace {

static_assert(std::atomic<bool>::is_always_lock_free, "the flag must be async-signal-safe");
static_assert(std::atomic<int>::is_always_lock_free, "the signal number must be async-signal-safe");

// Process-wide by nature: a signal handler can reach nothing else.
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
std::atomic<bool> g_installed{false};
struct sigaction g_old_int {};
struct sigaction g_old_term {};

extern "C" void on_stop_signal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
}

}  // namespace

SignalStop::SignalStop() {
  if (g_installed.exchange(true)) {
    throw LinkError(LinkError::Kind::Refused, "a SignalStop is already installed");
  }
  g_stop.store(false);
  g_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: waits return EINTR and the loop looks at the flag
  if (sigaction(SIGINT, &sa, &g_old_int) < 0) {
    const int err = errno;
    g_installed.store(false);
    throw LinkError(LinkError::Kind::Io,
                    "installing the SIGINT handler failed: " + errno_text(err));
  }
  if (sigaction(SIGTERM, &sa, &g_old_term) < 0) {
    const int err = errno;
    sigaction(SIGINT, &g_old_int, nullptr);
    g_installed.store(false);
    throw LinkError(LinkError::Kind::Io,
                    "installing the SIGTERM handler failed: " + errno_text(err));
  }
}

SignalStop::~SignalStop() {
  sigaction(SIGTERM, &g_old_term, nullptr);
  sigaction(SIGINT, &g_old_int, nullptr);
  g_installed.store(false);
}

const std::atomic<bool>& SignalStop::flag() {
  return g_stop;
}

int SignalStop::signal_number() {
  return g_signal.load();
}

}  // namespace tendril::link
