#pragma once
// Real-time scheduling of a service's threads (Linux SCHED_FIFO), for the control path.
//
// On a machine that runs many processes, a time-shared thread woken by a sample may wait for a
// CPU for milliseconds; a SCHED_FIFO thread preempts every time-shared one at once. The drone's
// control path (detector, estimator, avoidance) sleeps between samples and uses a few percent
// of a core each, so at real-time priority it keeps its latency while observers (logger,
// monitor) and pilots share what is left. The kernel's real-time throttling
// (sched_rt_runtime_us) still keeps 5 % of each second for time-shared threads.
//
//   CLI: --rt-priority P (add_rt_priority_option); before the mesh::Participant exists:
//   apply_rt_priority(P, "detector drone1");  // Fast DDS's threads, created later, inherit it

#include <string>

namespace CLI {
class App;
}

namespace orcamesh::mesh {

/// Highest priority a service may ask for (99 is left to the kernel's and tools' own threads).
inline constexpr int kMaxRtPriority = 98;

/// Puts the calling thread under SCHED_FIFO at `priority`, in [1, kMaxRtPriority]. Threads it
/// creates afterwards inherit the policy and priority (glibc's default PTHREAD_INHERIT_SCHED).
/// Returns "" on success, otherwise why it was refused (no CAP_SYS_NICE, RLIMIT_RTPRIO, a
/// container without a real-time budget, a priority out of range); the thread is then unchanged.
std::string make_thread_realtime(int priority);

/// Adds `--rt-priority P` (0..kMaxRtPriority, default 0 = time-shared) to a service's CLI.
void add_rt_priority_option(CLI::App& app, int& priority);

/// For a service's main thread before it creates its participant: priority 0 does nothing;
/// otherwise make_thread_realtime(priority) and one line on stderr naming `who` that says
/// whether every thread of the service now runs SCHED_FIFO or, refused, stays time-shared
/// (the service runs either way). Returns whether it is real-time.
bool apply_rt_priority(int priority, const std::string& who);

}  // namespace orcamesh::mesh
