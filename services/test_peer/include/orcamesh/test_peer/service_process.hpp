#pragma once
// One service under test as a child process, for the services' DDS tests (target
// orcamesh::test_peer): started with its arguments, its stdout (the counters line) kept in a
// file of the test, stopped with SIGTERM as a user stops it.

#include <sys/types.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "orcamesh/node/counters.hpp"

namespace orcamesh::test_peer {

class ServiceProcess {
 public:
  /// Starts argv[0] (a path) with argv, the test's environment and stderr; stdout goes to a
  /// file. Throws std::runtime_error when it cannot be started.
  explicit ServiceProcess(std::vector<std::string> argv);
  /// Kills (SIGKILL) a process still running and removes the stdout file.
  ~ServiceProcess();
  ServiceProcess(const ServiceProcess&) = delete;
  ServiceProcess& operator=(const ServiceProcess&) = delete;

  /// True while the process runs (it has not exited or been stopped).
  bool alive();

  struct Stopped {
    bool clean = false;  ///< exited by itself with status 0
    int wait_status = 0;
    std::string out;     ///< everything it wrote on stdout
  };
  /// SIGTERM, then waits for the exit (a process that already exited is only reaped).
  Stopped stop();

 private:
  pid_t pid_ = -1;
  std::optional<int> exited_status_;  // reaped by alive()
  std::string stdout_path_;
};

/// The last counters line of `service` in `out` (node::parse_counters_line); nullopt without one.
std::optional<node::CountersLine> counters_of(const std::string& out, std::string_view service);

/// The number after "<key>=" on the last line of `out` that starts with `line_prefix` (lines
/// that are not a counters line, e.g. the simulator's `sim_time_s=...`); nullopt without one.
std::optional<double> field_of(const std::string& out, std::string_view line_prefix, std::string_view key);

}  // namespace orcamesh::test_peer
