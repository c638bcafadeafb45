// A peer of orcamesh_estimator for its DDS test. It plays drone1's detector and flight
// controller: odometry at 60 Hz (hovering, level) and one detection per frame at 30 Hz of
// drone2's tag 4 straight ahead at 3 m, and reads rt/drone1/relative_states. Phases (s):
//   A [0, 2)   odometry + detections        -> states published, drone2 tracked
//   B [2, 3)   detections only (odometry lost) -> states withheld after the odometry deadline
//   C [3, 4)   odometry + detections        -> states published again
//   D [4, 8.5) odometry only (detector lost) -> states keep coming; drone2 coasts, then is dropped
// Per phase it prints how many states arrived after the phase's first `settle` seconds and
// the track status of the last one.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/test_peer/hostile.hpp"

namespace mesh = orcamesh::mesh;
namespace peer = orcamesh::test_peer;

namespace {

struct Phase {
  const char* name;
  double start_s, end_s;
  bool odometry, detections;
};

struct Seen {
  std::uint64_t count = 0;
  int tracks = -1;       // of the last state
  int tracked = -1;      // of drone2 in the last state (1 tracked, 0 coasting, -1 absent)
  double p_x = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"estimator_test_peer"};
  double settle_s = 0.4;
  app.add_option("--settle", settle_s, "seconds at the start of each phase not counted");
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  CLI11_PARSE(app, argc, argv);
  mesh::MeshConfig cfg = mesh_options.resolve();
  cfg.drone = "drone1";
  mesh::Participant participant(cfg, "estimator_test_peer");

  const std::vector<Phase> phases{{"A", 0.0, 2.0, true, true},
                                  {"B", 2.0, 3.0, false, true},
                                  {"C", 3.0, 4.0, true, true},
                                  {"D", 4.0, 8.5, true, false}};
  std::mutex mutex;
  std::vector<Seen> seen(phases.size());
  std::atomic<double> t0{0.0};
  std::atomic<int> phase_now{-1};
  std::atomic<double> phase_start{0.0};

  mesh::ReaderHandlers<orcamesh_msgs::msg::RelativeStates> hr;
  hr.on_sample = [&](const orcamesh_msgs::msg::RelativeStates& m, const mesh::SampleMeta&) {
    const int k = phase_now.load();
    if (k < 0 || mesh::wall_now_s() - phase_start.load() < settle_s) return;
    std::lock_guard<std::mutex> lock(mutex);
    Seen& s = seen[static_cast<std::size_t>(k)];
    ++s.count;
    s.tracks = static_cast<int>(m.states().size());
    s.tracked = -1;
    for (const auto& st : m.states()) {
      if (st.other_drone() == "drone2") {
        s.tracked = st.tracked() ? 1 : 0;
        s.p_x = st.p_rel_world().x();
      }
    }
  };
  auto states = participant.make_reader<orcamesh_msgs::msg::RelativeStatesPubSubType>(
      mesh::topics::relative_states, mesh::QosKind::control, std::move(hr));
  auto odom_writer = participant.make_writer<nav_msgs::msg::OdometryPubSubType>(mesh::topics::odometry, mesh::QosKind::sensor);
  auto det_writer =
      participant.make_writer<orcamesh_msgs::msg::DetectionsPubSubType>(mesh::topics::detections, mesh::QosKind::control);

  // Wait until the estimator's readers and writer have matched (discovery takes ~1 s).
  for (int i = 0; i < 100 && (odom_writer.stats().matched < 1 || det_writer.stats().matched < 1 ||
                              states.stats().matched < 1);
       ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }

  t0 = mesh::wall_now_s();
  const double period = 1.0 / 60.0;
  for (long tick = 0;; ++tick) {
    const double t = static_cast<double>(tick) * period;
    if (t >= phases.back().end_s) break;
    int k = 0;
    while (t >= phases[static_cast<std::size_t>(k)].end_s) ++k;
    if (k != phase_now.load()) {
      phase_start = mesh::wall_now_s();
      phase_now = k;
    }
    const Phase& ph = phases[static_cast<std::size_t>(k)];
    const double stamp = mesh::wall_now_s();
    if (ph.odometry) odom_writer.write(peer::hover_odometry("drone1", stamp));
    if (ph.detections && tick % 2 == 0) det_writer.write(peer::tag_detections("drone1", stamp));
    const double next = t0 + static_cast<double>(tick + 1) * period;
    std::this_thread::sleep_for(std::chrono::duration<double>(std::max(0.0, next - mesh::wall_now_s())));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::lock_guard<std::mutex> lock(mutex);
  for (std::size_t k = 0; k < phases.size(); ++k) {
    std::printf("phase %s states=%llu tracks=%d drone2_tracked=%d p_x=%.3f\n", phases[k].name,
                static_cast<unsigned long long>(seen[k].count), seen[k].tracks, seen[k].tracked, seen[k].p_x);
  }
  return 0;
}
