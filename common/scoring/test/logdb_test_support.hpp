#pragma once
// Helpers shared by the LogWriter tests (logdb_test.cpp, logdb_disk_full_test.cpp).

#include <chrono>
#include <functional>
#include <string>
#include <thread>

#include "orcamesh/scoring/logdb.hpp"

namespace orcamesh::scoring::logdb::test {

/// The counters as the failure message of an assertion.
inline std::string describe(const WriterCounters& c) {
  std::string s;
  for (const auto& [k, v] : counter_fields(c)) s += k + "=" + std::to_string(static_cast<long long>(v)) + " ";
  return s + "last_error=" + c.last_error;
}

/// Polls `done` every 5 ms for up to timeout_s; true when it became true.
inline bool wait_until(const std::function<bool()>& done, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace orcamesh::scoring::logdb::test
