#pragma once
// The simulator's run, DDS-free: the layout of its outbox (which slots each sensor of each
// drone uses) and its final lines on stdout. orcamesh_sim fills them; tests and scripts read
// the lines (deploy/flight_report.py, tests/multihost/bench_scale.sh, services/sim/test/).
//
// Final lines, in this order, once at the end of a run:
//   collision <a> <b> start_s=S end_s=S max_depth_m=M           one per collision event
//   sim_time_s=S collisions=N slips=N rejected_commands=N deadline_hovers=N commands_applied=N
//     cmd_age_median_ms=X cmd_age_p99_ms=X frame_late_median_ms=X frame_late_p99_ms=X
//     camera_render_median_ms=X camera_render_p99_ms=X camera_write_late_median_ms=X
//     camera_write_late_p99_ms=X camera_frames_dropped=N odometry_dropped=N mocap_dropped=N
//     rejected_samples=N late_commands=N rejected_yaw_rate_commands=N late_yaw_rate_commands=N
//     rejected_samples=N
// (the second is one line). Times: %.3f s; percentiles: %.1f ms, -1.0 for no samples.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "orcamesh/world/pacing.hpp"
#include "orcamesh/world/world.hpp"

namespace orcamesh::world {

/// The outbox of the simulator's sensor thread for n drones with c rig cameras each. Each
/// sensor has its own slots, used in turn (SlotRing), so its newest `depth` samples wait and an
/// older one is dropped. Cameras are streams k = drone * c + camera:
///   images   [0, images_end)            kImageDepth per camera stream (100 ms at 30 Hz)
///   odometry [images_end, odometry_end) kOdometryDepth per drone (100 ms at 60 Hz)
///   mocap    [odometry_end, mocap_end)  kMocapDepth (320 ms at 100 Hz: the logger's truth)
///   camera_info [mocap_end, size)       one per camera stream, so a dropped frame keeps its info
struct OutboxLayout {
  static constexpr std::size_t kImageDepth = 3, kOdometryDepth = 6, kMocapDepth = 32;
  /// Throws std::invalid_argument for cameras_per_drone 0.
  explicit OutboxLayout(std::size_t drones, std::size_t cameras_per_drone = 1);

  std::size_t drones() const { return n_; }
  std::size_t camera_streams() const { return n_ * cameras_; }
  std::size_t images_end() const { return camera_streams() * kImageDepth; }
  std::size_t odometry_end() const { return images_end() + n_ * kOdometryDepth; }
  std::size_t mocap_end() const { return odometry_end() + kMocapDepth; }
  std::size_t size() const { return mocap_end() + camera_streams(); }
  /// Camera stream k's image slots (k < camera_streams()); drone i's odometry slots (i < drones()).
  SlotRing image_ring(std::size_t k) const { return {k * kImageDepth, kImageDepth}; }
  SlotRing odometry_ring(std::size_t i) const { return {images_end() + i * kOdometryDepth, kOdometryDepth}; }
  SlotRing mocap_ring() const { return {odometry_end(), kMocapDepth}; }
  std::size_t camera_info_slot(std::size_t k) const { return mocap_end() + k; }

 private:
  std::size_t n_;
  std::size_t cameras_;
};

/// Samples of one quantity for percentiles, at most `cap` of them (the first ones are kept).
class SampleSeries {
 public:
  explicit SampleSeries(std::size_t cap) : cap_(cap) {}
  void add(double v) {
    if (values_.size() < cap_) values_.push_back(v);
  }
  std::size_t size() const { return values_.size(); }
  /// 1e3 times the value at rank floor(q (n - 1)) of the sorted samples (q in [0, 1]): a time
  /// in s as ms; -1 when there are none.
  double percentile_ms(double q) const;

 private:
  std::size_t cap_;
  std::vector<double> values_;
};

/// What the final line reports.
struct SimReport {
  double sim_time_s = 0.0;
  std::size_t collisions = 0;
  std::uint64_t slips = 0;
  std::uint64_t rejected_commands = 0;  ///< the world refused them (World::rejected_commands)
  std::uint64_t deadline_hovers = 0;    ///< cmd_velocity deadline misses that hovered a drone
  /// Cooperative drones' commands, age at the step that applies it (image capture -> actuation), s.
  SampleSeries command_age_s{1000000};
  /// Per camera tick: wall time minus the frames' stamp before rendering (physics behind), s.
  SampleSeries frame_late_s{100000};
  /// Per camera tick: time to render the due cameras, s.
  SampleSeries camera_render_s{100000};
  /// Per written frame: wall time after its write minus its stamp, s.
  SampleSeries camera_write_late_s{100000};
  std::size_t camera_frames_dropped = 0, odometry_dropped = 0, mocap_dropped = 0;
  /// Commands the readers refused (malformed, or stamped ahead of the world's clock by more
  /// than the vehicle's command timeout) before they reached the world.
  std::uint64_t rejected_samples = 0;
  /// Commands that reached the world after their actuation time (World::late_commands): the
  /// control path took longer than dynamics.actuation_delay_s.
  std::uint64_t late_commands = 0;
  /// The same two counts of the yaw-rate channel (active yaw; World::rejected_yaw_rate_commands,
  /// World::late_yaw_rate_commands): 0 while no drone turns on command.
  std::uint64_t rejected_yaw_rate_commands = 0, late_yaw_rate_commands = 0;
};

/// The `sim_time_s=...` line (no newline).
std::string format_sim_line(const SimReport& r);
/// The `collision <a> <b> ...` line of e between drones named a and b (no newline).
std::string format_collision_line(const CollisionEvent& e, const std::string& a, const std::string& b);

}  // namespace orcamesh::world
