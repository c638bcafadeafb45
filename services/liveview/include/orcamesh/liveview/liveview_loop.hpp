#pragma once
// The live view's worker loop: what it reads (monitor::Monitor's meters and discovery,
// LiveReaders' scene) turned into the page's two messages and pushed to the browsers.
//
//   scene  every scene_period_s: observe::LiveScene::snapshot (truth, estimates, commands,
//          decisions, alarms)
//   mesh   every mesh_period_s: observe::mesh_summary of the monitor's report (rates, deadline
//          misses, isolation), plus {"liveview": {rejected_samples, readers, clients}}

#include <cstdint>
#include <mutex>

#include "orcamesh/liveview/http_server.hpp"
#include "orcamesh/liveview/live_readers.hpp"
#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/monitor/monitor.hpp"
#include "orcamesh/node/counters.hpp"
#include "orcamesh/observe/live.hpp"

namespace orcamesh::liveview {

struct LoopParams {
  double scene_period_s = 0.1;  ///< > 0
  double mesh_period_s = 1.0;   ///< > 0
  double duration_s = 0.0;      ///< stop after this, s; 0: until stopped
};

struct LoopCounters {
  std::uint64_t scenes = 0, mesh_reports = 0;
};

/// Runs until `stop` (or the duration). `scene` is guarded by `scene_mutex` (the readers' too).
LoopCounters run_liveview(const mesh::ShutdownSignal& stop, const LoopParams& p, monitor::Monitor& monitor,
                          LiveReaders& readers, observe::LiveScene& scene, std::mutex& scene_mutex,
                          HttpServer& server);

/// The final counters line: counters liveview world: scenes mesh_reports http_requests
/// websocket_clients messages_sent send_failures rejected_samples.
node::CountersLine counters_line(const LoopCounters& loop, const ServerCounters& server, std::uint64_t rejected);

}  // namespace orcamesh::liveview
