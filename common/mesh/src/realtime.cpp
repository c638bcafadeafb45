#include "orcamesh/mesh/realtime.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstdio>
#include <cstring>

#include <CLI/CLI.hpp>

namespace orcamesh::mesh {

std::string make_thread_realtime(int priority) {
  if (priority < 1 || priority > kMaxRtPriority)
    return "priority " + std::to_string(priority) + " is outside [1, " + std::to_string(kMaxRtPriority) + "]";
  sched_param sp{};
  sp.sched_priority = priority;
  if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp); rc != 0) return std::strerror(rc);
  return "";
}

void add_rt_priority_option(CLI::App& app, int& priority) {
  app.add_option("--rt-priority", priority,
                 "SCHED_FIFO priority of every thread of this service (Fast DDS's too), 1..98; 0 = time-shared. "
                 "Needs CAP_SYS_NICE or an RLIMIT_RTPRIO at least this high (containers: ulimits rtprio); refused, the "
                 "service says so and runs time-shared")
      ->check(CLI::Range(0, kMaxRtPriority))
      ->capture_default_str();
}

bool apply_rt_priority(int priority, const std::string& who) {
  if (priority <= 0) return false;
  const std::string why = make_thread_realtime(priority);
  if (why.empty()) {
    std::fprintf(stderr, "%s: SCHED_FIFO priority %d for every thread\n", who.c_str(), priority);
    return true;
  }
  std::fprintf(stderr, "%s: --rt-priority %d not applied (%s): time-shared\n", who.c_str(), priority, why.c_str());
  return false;
}

}  // namespace orcamesh::mesh
