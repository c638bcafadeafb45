#pragma once
// A process supervisor: runs services as local processes, in dependency order, restarts
// them by policy, and stops the whole tree.
//
// Each service runs in its own process group (so its own children are stopped with it), with
// stdin from /dev/null and stdout+stderr appended to its log file, a "=== start N ===" line
// before every start. With a network namespace name, the child enters
// /var/run/netns/NAME (setns, as `ip netns exec` does) before exec. Children get
// PR_SET_PDEATHSIG(SIGTERM), so even a SIGKILL of the launcher does not leave them running.
//
// Stopping (request_stop(), a deadline, or --exit-code-from's service ending): every running
// service gets its stop signal (dependents first), then SIGKILL to its group after its
// grace period. The launcher returns only when every child has been reaped.
//
// POSIX only, no DDS; this is the launcher's engine, kept apart from its command line so it
// can be tested with small shell commands.

#include <atomic>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "orcamesh/launcher/compose.hpp"
#include "orcamesh/launcher/restart.hpp"

namespace orcamesh::launcher {

struct ProcessSpec {
  std::string name;
  std::vector<std::string> argv;  ///< argv[0] with '/' is run as is, without '/' through PATH
  std::vector<std::pair<std::string, std::string>> environment;  ///< added to the launcher's
  std::vector<Dependency> depends_on;  ///< names among the specs given
  RestartSpec restart;
  int stop_signal = SIGTERM;
  double stop_grace_period_s = 10.0;
  std::string working_dir;
  std::string log_path;  ///< required
  std::string netns;     ///< "" = the launcher's own network namespace
};

/// What happened to one service, for reports and tests.
struct ServiceRecord {
  std::string name;
  int starts = 0;
  int restarts = 0;
  bool running = false;
  bool start_failed = false;           ///< exec failed (bad path, netns missing, ...)
  std::optional<ExitStatus> last_exit;  ///< of the latest run
  std::string last_error;
  /// CPU time (user + system) of every finished run, s, and the largest resident set of any
  /// run, KiB (from wait4's rusage: the service's own process, not its children).
  double cpu_s = 0.0;
  double wall_s = 0.0;  ///< running time of every finished run, s
  long max_rss_kib = 0;
};

struct SupervisorOptions {
  BackoffParams backoff;
  /// Stop everything after this long (seconds); nullopt = run until stopped.
  std::optional<double> duration_s;
  /// When this service exits (for good: no restart), stop everything and return its code.
  std::string exit_code_from;
  /// Print one line per event (start, exit, restart, stop) to stderr.
  bool verbose = true;
  /// Prefix for event lines, e.g. "drone1".
  std::string label;
};

class Supervisor {
 public:
  /// `specs` must be in a valid start order (see start_order()); throws std::invalid_argument
  /// for an unknown dependency, an empty argv or a missing log path.
  Supervisor(std::vector<ProcessSpec> specs, SupervisorOptions options);
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  /// Runs until stopped. Returns 0 after a requested or timed stop, the exit code of
  /// `exit_code_from` when that ended the run (128+signal for a signal), or 1 when a service
  /// could not be started at all or a dependency that had to complete successfully failed.
  int run();

  /// Async-signal-safe: asks run() to stop everything. Idempotent.
  void request_stop();

  /// Installs SIGINT/SIGTERM handlers that call request_stop() on this supervisor (one per
  /// process); SIGPIPE is ignored.
  void install_signal_handlers();

  const std::vector<ServiceRecord>& records() const { return records_; }
  /// The records as a JSON object {"services":[{...}]} for --status-file.
  std::string records_json() const;

 private:
  struct Child {
    explicit Child(RestartTracker t) : tracker(std::move(t)) {}
    int pid = -1;                       // -1: not running
    double started_at_s = 0.0;
    std::optional<double> start_at_s;   // scheduled (re)start
    RestartTracker tracker;
    bool finished = false;              // exited for good
    bool completed_ok = false;          // finished with exit code 0
    bool kill_sent = false;
    double stop_deadline_s = 0.0;
  };
  void start(std::size_t index);
  void reap();
  void stop_all();
  bool dependencies_ready(std::size_t index, bool* failed) const;
  void event(const std::string& what) const;
  double now_s() const;

  std::vector<ProcessSpec> specs_;
  SupervisorOptions options_;
  std::vector<ServiceRecord> records_;
  std::vector<Child> children_;
  int wake_pipe_[2] = {-1, -1};
  std::atomic<bool> stop_requested_{false};
  bool stopping_ = false;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace orcamesh::launcher
