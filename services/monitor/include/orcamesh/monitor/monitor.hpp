#pragma once
// The monitor on the mesh (target orcamesh::monitor_mesh, for orcamesh_monitor): what it reads
// and how its modes run. What it computes is orcamesh::observe's (meter.hpp, graph.hpp,
// report.hpp), without DDS.
//
// From discovery: participants and their hosts, topics and types, who reads whom. For every
// topic of a type in idl/ it subscribes once (best effort, keep last 1: it never slows a
// writer down, and every sample that arrives is counted in the callback, so at 30 Hz on many
// drones it does not fall behind) and measures rate, gaps, transport latency (reception - DDS
// source stamp) and age (reception - header stamp). From every participant's
// rt/<ns>/mesh/stats: deadline misses and liveliness losses per endpoint, and each endpoint's
// own rate over the measured time (what a drone's services wrote and took, even when the
// monitor, time-shared below the control path, falls behind or leaves a topic's payloads out). From its own
// readers: the number of live writers per topic and how often one was lost.

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/observe/report.hpp"

namespace orcamesh::monitor {

class Monitor {
 public:
  /// Observes through `participant` (which must outlive this); `subscribe` false: discovery
  /// and mesh stats only, no data topics; `image_payloads` false: no camera image topic is
  /// subscribed (each frame would be copied to the monitor; their rates come from the
  /// writers' and readers' own counters, own_counters in the report).
  Monitor(mesh::Participant& participant, bool subscribe, bool image_payloads = true);
  /// Readers first (no callback runs after their destructor), then the states they write.
  ~Monitor();
  Monitor(const Monitor&) = delete;
  Monitor& operator=(const Monitor&) = delete;

  /// Subscribes to topics that appeared since the last call.
  void update();
  /// At the last update(): every reader has matched every writer discovery showed on its topic.
  /// Only of the topics discovered so far: before discovery has shown anything it is true.
  bool settled() const { return settled_; }
  /// Starts every meter again (the end of a warm-up).
  void reset_meters();
  /// What was observed until now (observe::make_report's inputs).
  observe::ReportInputs observed();

 private:
  struct TopicState;
  using Factory = std::function<void(TopicState&, const std::string&, const std::string&)>;
  template <class PubSub>
  void register_type();
  void subscribe_stats(TopicState& state, const std::string& ns, const std::string& rest);

  mesh::Participant& participant_;
  bool subscribe_;
  bool image_payloads_;
  std::map<std::string, Factory> factories_;
  std::atomic<bool> settled_{false};
  std::mutex topics_mutex_;
  std::map<std::string, std::unique_ptr<TopicState>> topics_;
  std::mutex stats_mutex_;
  std::map<std::string, orcamesh_msgs::msg::MeshStats> stats_by_participant_;
  /// Per participant, the first mesh stats received after the last reset_meters (the start of
  /// the endpoints' own rates in the report).
  std::map<std::string, orcamesh_msgs::msg::MeshStats> stats_at_reset_;
  double t_reset_ = mesh::wall_now_s();
  // The writers' liveliness is judged on this monotonic clock (writer_liveness.hpp).
  std::chrono::steady_clock::time_point steady_epoch_ = std::chrono::steady_clock::now();
};

struct RunOptions {
  double duration_s = 0.0;  ///< to observe, s (once: 0 means 10; check-isolation: 3; live: 0 = until stopped)
  double warmup_s = 0.0;    ///< counts of the first warmup_s are discarded, s
  /// once, after a warm-up: how much longer the window may wait for every reader to match, s
  double settle_max_s = 10.0;
  double period_s = 1.0;    ///< live view refresh period, s
  bool plain = false;       ///< live: appended text instead of a refreshed screen
  std::string json_path;    ///< write the report here (once: at the end; live: every period); empty: no
  std::string stalls_path;  ///< once: the machine's stalls (observe::read_stalls); empty: none
};

/// The mesh configuration of an observer of the whole mesh (the monitor, the live view): the
/// options resolved (`drone_option_given`: --drone was on the command line), in the world's
/// namespace unless --drone or the --config file's mesh: section says otherwise, the file's
/// unknown keys refused, and against a discovery server a SUPER_CLIENT: an observer must see the
/// whole graph, not only the endpoints matching its own (a plain client would see almost nothing
/// and the isolation check would have nothing to check). Throws what MeshOptions::resolve throws.
mesh::MeshConfig observer_config(mesh::MeshOptions& options, bool drone_option_given);

/// --once / --check-isolation: observes for warmup + duration (after a warm-up the window starts
/// once every reader has matched its writers, at most settle_max_s later), prints the report (when
/// `print_report`), the isolation verdict and the rate checks on `os`. Returns the exit code:
/// 0, 3 when `check_isolation` and isolation does not hold, 4 when a rate check failed.
int run_once(Monitor& m, const mesh::ShutdownSignal& stop, RunOptions o, observe::ReportChecks checks,
             bool print_report, bool check_isolation, std::ostream& os);

/// The live view until `stop` (or the duration), headed by `title`. Returns 0.
int run_live(Monitor& m, const mesh::ShutdownSignal& stop, const RunOptions& o, const observe::ReportChecks& checks,
             const std::string& title, std::ostream& os);

}  // namespace orcamesh::monitor
