#pragma once
// Clean shutdown on SIGINT / SIGTERM. The signal handler only sets a flag and writes one byte
// to a pipe (both async-signal-safe); the main thread waits on it and then lets RAII tear the
// mesh down (readers, writers, participant: no SHM segment left behind).
//
//   auto& stop = orcamesh::mesh::ShutdownSignal::install();
//   while (!stop.wait_for(std::chrono::milliseconds(100))) { /* periodic work */ }

#include <atomic>
#include <chrono>

namespace orcamesh::mesh {

class ShutdownSignal {
 public:
  /// Installs the SIGINT and SIGTERM handlers (once per process; later calls return the same
  /// object). Throws std::system_error when the pipe or handlers cannot be set up.
  static ShutdownSignal& install();
  /// True once a signal arrived or request() was called.
  bool requested() const { return flag_.load(std::memory_order_acquire); }
  /// Waits up to `timeout` for shutdown; returns requested().
  bool wait_for(std::chrono::milliseconds timeout) const;
  /// Asks for shutdown from code (idempotent, thread-safe).
  void request();
  /// The signal number that asked for shutdown (0 when request() did or nothing did).
  int signal_number() const { return signal_.load(); }

 private:
  ShutdownSignal();
  static void handle(int signo);
  std::atomic<bool> flag_{false};
  std::atomic<int> signal_{0};
  int pipe_read_ = -1;
  int pipe_write_ = -1;
};

}  // namespace orcamesh::mesh
