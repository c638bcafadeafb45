#pragma once
// Shared by the detector benchmarks: every benchmark iteration processes the same whole set of
// frames (so the bare library and the core see identical work), and the per-frame wall times
// of all iterations give the median and 99th percentile reported as counters. Per-frame times
// are this thread's CPU time (CLOCK_THREAD_CPUTIME_ID), so that other processes on the shared
// 2-core machine do not inflate them; the benchmark's own Time column is wall time.
#include <algorithm>
#include <ctime>
#include <vector>

#include <benchmark/benchmark.h>

namespace orcamesh::vision::bench {

class FrameTimes {
 public:
  /// Times f() and returns its thread CPU time (ms).
  template <typename F>
  double time(F&& f) {
    const double t0 = thread_cpu_ms();
    f();
    ms_.push_back(thread_cpu_ms() - t0);
    return ms_.back();
  }
  void report(benchmark::State& state, std::size_t frames_per_iteration) {
    std::sort(ms_.begin(), ms_.end());
    if (ms_.empty()) return;
    state.counters["median_frame_cpu_ms"] = ms_[ms_.size() / 2];
    state.counters["p99_frame_cpu_ms"] = ms_[std::min(ms_.size() - 1, ms_.size() * 99 / 100)];
    state.counters["frames"] = static_cast<double>(frames_per_iteration);
  }

 private:
  static double thread_cpu_ms() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
  }
  std::vector<double> ms_;
};

}  // namespace orcamesh::vision::bench
