#pragma once
// Restart decisions for the local launcher, as docker's restart policies make them.
//
// Docker semantics kept here:
//   no             never restart.
//   always         restart after every exit, whatever the status.
//   unless-stopped as always (a local process cannot be "stopped by the user" except by
//                  stopping the launcher, which restarts nothing).
//   on-failure[:N] restart only after a failure: a non-zero exit code, or death by a signal
//                  (docker reports 128+signal, which is non-zero); at most N restarts when N>0.
// Backoff: the delay before restart k (k = 1, 2, ...) is initial * factor^(k-1), capped at
// max; a run that lasted at least reset_after_s resets the sequence to the initial delay (a
// service that crashes once a day must not wait as long as one that crash-loops).
// Time is passed in (seconds on any monotonic clock), so the logic is tested without waiting.

#include <optional>
#include <string>

#include "orcamesh/launcher/compose.hpp"

namespace orcamesh::launcher {

struct BackoffParams {
  double initial_delay_s = 0.1;  ///< first restart delay, > 0
  double factor = 2.0;           ///< growth per consecutive restart, >= 1
  double max_delay_s = 10.0;     ///< cap, >= initial_delay_s
  double reset_after_s = 10.0;   ///< a run at least this long resets the backoff, > 0
  /// Throws std::invalid_argument naming the field when out of range.
  void validate() const;
};

/// How a process ended.
struct ExitStatus {
  bool signaled = false;  ///< true: killed by `code` as a signal number
  int code = 0;           ///< exit code, or signal number when signaled
  bool failed() const { return signaled || code != 0; }
  /// "exit code 3" / "signal 9 (Killed)".
  std::string describe() const;
};

class RestartTracker {
 public:
  RestartTracker(RestartSpec spec, BackoffParams params);

  /// Called when the process exited after running `run_time_s`. `stopping` is true when
  /// the launcher itself is shutting down (nothing restarts then). Returns the delay before
  /// the next start, or nullopt when the process must stay down.
  std::optional<double> on_exit(const ExitStatus& status, double run_time_s, bool stopping);

  /// Restarts granted so far.
  int restarts() const { return restarts_; }
  const RestartSpec& spec() const { return spec_; }

 private:
  RestartSpec spec_;
  BackoffParams params_;
  int restarts_ = 0;
  int consecutive_ = 0;  // restarts since the last long run
  int failures_counted_ = 0;  // on-failure: restarts counted against max_retries
};

}  // namespace orcamesh::launcher
