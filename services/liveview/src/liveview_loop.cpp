#include "orcamesh/liveview/liveview_loop.hpp"

#include <algorithm>
#include <chrono>

namespace orcamesh::liveview {

using Clock = std::chrono::steady_clock;

namespace {

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

LoopCounters run_liveview(const mesh::ShutdownSignal& stop, const LoopParams& p, monitor::Monitor& monitor,
                          LiveReaders& readers, observe::LiveScene& scene, std::mutex& scene_mutex,
                          HttpServer& server) {
  LoopCounters c;
  const auto t0 = Clock::now();
  auto next_scene = t0, next_mesh = t0 + seconds(p.mesh_period_s / 2);
  while (!stop.requested()) {
    const auto now = Clock::now();
    if (p.duration_s > 0.0 && now - t0 >= seconds(p.duration_s)) break;
    if (now >= next_scene) {
      readers.update();
      nlohmann::json j;
      {
        std::lock_guard<std::mutex> lock(scene_mutex);
        j = scene.snapshot(mesh::wall_now_s());
      }
      server.broadcast("scene", j.dump());
      ++c.scenes;
      while (next_scene <= now) next_scene += seconds(p.scene_period_s);
    }
    if (now >= next_mesh) {
      monitor.update();
      nlohmann::json j = observe::mesh_summary(observe::make_report(monitor.observed(), observe::ReportChecks{}));
      j["liveview"] = {{"rejected_samples", readers.rejected_samples()},
                       {"readers", readers.readers()},
                       {"clients", server.clients()}};
      server.broadcast("mesh", j.dump());
      ++c.mesh_reports;
      while (next_mesh <= now) next_mesh += seconds(p.mesh_period_s);
    }
    // Never a negative wait (poll would take it as forever) when the next message is already due.
    const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(std::min(next_scene, next_mesh) - Clock::now());
    stop.wait_for(std::max(wait, std::chrono::milliseconds(0)) + std::chrono::milliseconds(1));
  }
  return c;
}

node::CountersLine counters_line(const LoopCounters& loop, const ServerCounters& server, std::uint64_t rejected) {
  node::CountersLine line{"liveview", "world", {}};
  line.add("scenes", static_cast<double>(loop.scenes)).add("mesh_reports", static_cast<double>(loop.mesh_reports));
  line.add("http_requests", static_cast<double>(server.http_requests));
  line.add("websocket_clients", static_cast<double>(server.websocket_clients));
  line.add("messages_sent", static_cast<double>(server.messages_sent));
  line.add("send_failures", static_cast<double>(server.send_failures));
  line.add("rejected_samples", static_cast<double>(rejected));
  return line;
}

}  // namespace orcamesh::liveview
