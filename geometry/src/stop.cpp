// Stopping a long run cleanly (stop.h).
#include "crackmesh/geometry/stop.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>

#include "crackmesh/geometry/error.h"

namespace crackmesh::geometry {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int TIME_LIMIT = -1;
std::atomic<int> requested{0};  // the signal, TIME_LIMIT once the deadline passed, 0 for none
std::atomic<bool> has_deadline{false};
Clock::time_point deadline;
double limit_seconds = 0.0;
thread_local unsigned polls = 0;

extern "C" void on_signal(int signal) { request_stop(signal); }

}  // namespace

void request_stop(int signal) noexcept { requested.store(signal, std::memory_order_relaxed); }

void stop_on_signals() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  for (int signal : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    sigaction(signal, nullptr, &old);
    if (old.sa_handler != SIG_IGN) sigaction(signal, &action, nullptr);  // an ignored one stays so (a background job)
  }
}

void set_time_limit(double seconds) {
  limit_seconds = seconds;
  deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  has_deadline.store(seconds > 0, std::memory_order_relaxed);
}

int stop_signal() noexcept {
  const int signal = requested.load(std::memory_order_relaxed);
  return signal > 0 ? signal : 0;
}

void check_stop() {
  int signal = requested.load(std::memory_order_relaxed);
  // Once passed, the deadline stays passed: every later check stops too.
  if (signal == 0 && has_deadline.load(std::memory_order_relaxed) && (++polls & 255u) == 0 && Clock::now() >= deadline)
    requested.compare_exchange_strong(signal, TIME_LIMIT), signal = requested.load(std::memory_order_relaxed);
  if (signal == 0) return;
  if (signal == SIGINT) throw Error(ErrorCode::Stopped, "interrupted by SIGINT");
  if (signal == SIGTERM) throw Error(ErrorCode::Stopped, "terminated by SIGTERM");
  char text[128];
  std::snprintf(text, sizeof text, "stopped at the time limit of %g s (--time-limit)", limit_seconds);
  throw Error(ErrorCode::Stopped, text);
}

}  // namespace crackmesh::geometry
