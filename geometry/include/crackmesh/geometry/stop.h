// crackmesh::geometry — stopping a long run cleanly: a process-wide stop request, set by a
// signal (SIGINT, SIGTERM) or reached at a deadline, that the stages' loops poll between
// units of work. check_stop() throws geometry::Error{Stopped}; the callers' temporaries
// are removed as the error unwinds (outputs are written to a temporary name and renamed
// only when complete), and the command exits 130 / 143 for a signal, 1 at a time limit.
#pragma once

namespace crackmesh::geometry {

// Records a stop request from `signal` (SIGINT or SIGTERM); async-signal-safe, so a signal
// handler may call it.
void request_stop(int signal) noexcept;

// Installs handlers for SIGINT and SIGTERM that call request_stop.
void stop_on_signals();

// A time limit, `seconds` from now (<= 0: none).
void set_time_limit(double seconds);

// The signal a stop was requested by (0: none, or the time limit).
// (A stop, once requested or reached, stays: every later check_stop throws.)
int stop_signal() noexcept;

// Throws Error{Stopped} when a signal asked to stop or the time limit has passed:
// "interrupted by SIGINT", "terminated by SIGTERM", or "stopped at the time limit of N s
// (--time-limit)". Cheap: an atomic load, and the clock once in 256 calls.
void check_stop();

}  // namespace crackmesh::geometry
