// machine_stall_probe: when did this machine itself stop running the mesh?
//
// A thread at real-time priority (SCHED_FIFO, --priority, default 99) asks to wake every
// --period-ms (default 1 ms) and notes each wake-up that comes more than --threshold-ms late.
// Nothing in user space can hold such a thread off a CPU for milliseconds (it preempts every
// time-shared task, and the mesh's own real-time threads run far below 99), so a late wake-up
// is the machine's: the hypervisor not running the virtual CPU, or the kernel. Every stall is
// appended to --out as it ends, one line "start_s end_s" (wall clock, CLOCK_REALTIME: the same
// clock as the DDS source time stamps), so control_path_latency --stalls can tell which frames
// the machine stopped. Prints a summary line at the end:
//   wakeups=... stalls=... stalled_ms=... max_late_ms=... p99_late_ms=... p999_late_ms=...
// Needs CAP_SYS_NICE for the priority; without it it says so and runs time-shared (and then
// measures the scheduler's delays too, which the summary's first line states).
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace {

double to_s(const timespec& t) { return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec); }

timespec add_ns(timespec t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"machine_stall_probe: wake-ups of a real-time thread that come late are stalls of the machine itself"};
  double duration_s = 15.0, period_ms = 1.0, threshold_ms = 5.0;
  int priority = 99;
  std::string out_path;
  app.add_option("--duration", duration_s, "how long to watch, s")->check(CLI::Range(0.1, 3600.0));
  app.add_option("--period-ms", period_ms, "wake-up period, ms")->check(CLI::Range(0.1, 100.0));
  app.add_option("--threshold-ms", threshold_ms, "a wake-up this late or later is a stall, ms")
      ->check(CLI::Range(0.5, 1000.0));
  app.add_option("--priority", priority, "SCHED_FIFO priority, 1..99 (0: time-shared)")->check(CLI::Range(0, 99));
  app.add_option("--out", out_path, "file the stalls are appended to, one 'start_s end_s' line each")->required();
  CLI11_PARSE(app, argc, argv);

  bool realtime = false;
  if (priority > 0) {
    sched_param sp{};
    sp.sched_priority = priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (rc == 0) {
      realtime = true;
    } else {
      std::fprintf(stderr, "machine_stall_probe: SCHED_FIFO %d refused (%s): time-shared, so scheduler delays count too\n",
                   priority, std::strerror(rc));
    }
  }
  std::FILE* out = std::fopen(out_path.c_str(), "a");
  if (out == nullptr) {
    std::fprintf(stderr, "machine_stall_probe: --out %s: %s\n", out_path.c_str(), std::strerror(errno));
    return 1;
  }
  const long period_ns = static_cast<long>(period_ms * 1e6);
  std::vector<double> late_s;
  late_s.reserve(static_cast<std::size_t>(duration_s * 1e3 / period_ms) + 16);
  std::size_t stalls = 0;
  double stalled_s = 0.0;
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  const double end_s = to_s(next) + duration_s;
  for (;;) {
    next = add_ns(next, period_ns);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
    }
    timespec now{}, wall{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    clock_gettime(CLOCK_REALTIME, &wall);
    const double late = to_s(now) - to_s(next);
    late_s.push_back(late);
    if (late >= threshold_ms * 1e-3) {
      ++stalls;
      stalled_s += late;
      std::fprintf(out, "%.6f %.6f\n", to_s(wall) - late, to_s(wall));
      std::fflush(out);
    }
    if (to_s(now) >= end_s) break;
    if (late > 0.0) next = now;  // no catching up with a burst of wake-ups after a stall
  }
  std::fclose(out);
  auto pct = [&](double q) {
    if (late_s.empty()) return 0.0;
    std::vector<double> v = late_s;
    const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + k, v.end());
    return 1e3 * v[static_cast<std::size_t>(k)];
  };
  std::printf("machine_stall_probe: %s wakeups=%zu stalls=%zu stalled_ms=%.1f max_late_ms=%.2f p99_late_ms=%.3f "
              "p999_late_ms=%.3f threshold_ms=%.1f\n",
              realtime ? "SCHED_FIFO" : "time-shared", late_s.size(), stalls, 1e3 * stalled_s,
              late_s.empty() ? 0.0 : 1e3 * *std::max_element(late_s.begin(), late_s.end()), pct(0.99), pct(0.999),
              threshold_ms);
  return 0;
}
