// A peer of orcamesh_pilot for its DDS test: reads rt/world/mocap and rt/<drone>/preferred_velocity
// and prints how far each preferred-velocity stamp lies from the world clock (the newest mocap
// stamp when the sample arrived), after the first `--skip` samples.
//   prints "preferred count=<n> max_offset_s=<|stamp - mocap clock|> max_vx=<|vx|> mocap_count=<m>"
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "orcamesh/mesh/mesh.hpp"

namespace mesh = orcamesh::mesh;

int main(int argc, char** argv) {
  CLI::App app{"pilot_clock_peer"};
  double seconds = 4.0;
  std::string drone = "drone1";
  int skip = 5;
  app.add_option("--seconds", seconds, "how long to listen after the first preferred velocity, s");
  app.add_option("--pilot-drone", drone, "the drone whose pilot is read");
  app.add_option("--skip", skip, "preferred samples ignored at the start (discovery)");
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  CLI11_PARSE(app, argc, argv);
  mesh::MeshConfig cfg = mesh_options.resolve();
  cfg.drone = drone;
  mesh::Participant participant(cfg, "pilot_clock_peer");

  std::mutex mutex;
  double mocap_clock_s = NAN;
  long mocap_count = 0, preferred_count = 0, seen = 0;
  double max_offset_s = 0.0, max_vx = 0.0;

  mesh::ReaderHandlers<orcamesh_msgs::msg::MocapFrame> hm;
  hm.on_sample = [&](const orcamesh_msgs::msg::MocapFrame& m, const mesh::SampleMeta&) {
    std::lock_guard<std::mutex> lock(mutex);
    const double s = mesh::to_seconds(m.header().stamp());
    mocap_clock_s = std::isnan(mocap_clock_s) ? s : std::max(mocap_clock_s, s);
    ++mocap_count;
  };
  auto rm = participant.make_reader<orcamesh_msgs::msg::MocapFramePubSubType>(
      mesh::topics::mocap, mesh::QosKind::control, std::move(hm), {}, mesh::topics::world);
  std::atomic<bool> started{false};
  mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> hp;
  hp.on_sample = [&](const geometry_msgs::msg::TwistStamped& m, const mesh::SampleMeta&) {
    std::lock_guard<std::mutex> lock(mutex);
    started = true;
    if (++seen <= skip || std::isnan(mocap_clock_s)) return;
    ++preferred_count;
    max_offset_s = std::max(max_offset_s, std::abs(mesh::to_seconds(m.header().stamp()) - mocap_clock_s));
    max_vx = std::max(max_vx, std::abs(m.twist().linear().x()));
  };
  auto rp = participant.make_reader<geometry_msgs::msg::TwistStampedPubSubType>(mesh::topics::preferred_velocity,
                                                                               mesh::QosKind::control, std::move(hp));
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while (!started.load() && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  std::lock_guard<std::mutex> lock(mutex);
  std::printf("preferred count=%ld max_offset_s=%.4f max_vx=%.4f mocap_count=%ld\n", preferred_count, max_offset_s,
              max_vx, mocap_count);
  return 0;
}
