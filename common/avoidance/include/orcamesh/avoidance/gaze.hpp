#pragma once
// Active perception: where a drone turns its heading to look, decided from its own estimates
// only (no communication). A camera rig sees only its fields of view; turning the drone moves
// them to where a drone could come from, or to where a drone was last seen.
//
// Each decision (at now_s, with the drone's own heading estimate yaw and the pilot's preferred
// velocity, world-aligned axes) picks a target heading:
//   1. Attend: the nearest track within attend_range_m (horizontal), coasting tracks before
//      tracked ones (a coasting track is one the cameras lost: look where the estimator
//      predicts it, from where it was last seen). Target = the track's bearing atan2(p_rel_y,
//      p_rel_x) turned by the camera's mounting yaw that is closest to it (attend_camera_yaw_rad
//      of the rig: the forward camera, 0, by default), so the track sits in that camera's
//      centre. Keeping an approaching drone in view keeps its track measured instead of
//      coasting.
//   2. Scan: with no track to attend, sweep around the course: target = course + A tri(t / T),
//      tri a triangle wave in [-1, 1] with tri(0) = 0, t = now_s minus the first decision's (so a
//      drone sweeps alike on any clock: wall time in the mesh, world time in process),
//      A = scan_amplitude_rad, T = scan_period_s.
//      The course is the heading of the preferred velocity when its horizontal speed is at
//      least min_course_speed_mps, else the last such course (the start heading at first).
// Yaw-rate command = clamp(r + gain_per_s * wrap(target - yaw), +-max_rate_radps), r the sweep's
// own rate (+-4 A / T) while scanning, 0 while attending: fed forward, so the heading follows
// the sweep to its amplitude instead of trailing it by r / gain.
// The velocity command is not touched: ORCA and the pilot act in world-aligned axes, so the
// course is kept while the drone turns (world::YawLoop).
//
// Value type, deterministic; disabled (enabled = false, the default) it always returns 0 and
// the drone's yaw is never commanded, as in the paper.

#include <optional>
#include <vector>

#include "orcamesh/avoidance/avoidance.hpp"

namespace orcamesh::avoidance {

/// The largest yaw-rate command a drone may be given, rad/s: the bound of
/// GazeParams::max_rate_radps, and of cmd_velocity's angular.z on the wire (wire/twist.hpp).
inline constexpr double kMaxYawRateCommand_radps = 6.0;

struct GazeParams {
  bool enabled = false;               ///< false: yaw rate 0, never commanded
  double scan_amplitude_rad = 1.0;    ///< sweep half-width about the course, [0, pi]
  double scan_period_s = 4.0;         ///< one full sweep (left-right-left), (0, 60]
  double attend_range_m = 6.0;        ///< tracks nearer than this draw the gaze (horizontal), [0, 100]
  double gain_per_s = 2.0;            ///< yaw-rate per rad of heading error, (0, 20]
  double max_rate_radps = 1.0;        ///< largest yaw-rate command, (0, 6]
  double min_course_speed_mps = 0.1;  ///< slower preferred velocities keep the last course, (0, 5]
  /// Mounting yaws of the rig's cameras (rad, left positive): an attended track is centred in
  /// the camera that needs the least turn. Default: the forward camera alone.
  std::vector<double> attend_camera_yaw_rad{0.0};
  /// Throws std::invalid_argument naming the field ("GazeParams.<field>").
  void validate() const;
};

/// What a decision chose, for logs and tests.
enum class GazeMode { kOff, kAttend, kScan };

struct GazeDecision {
  GazeMode mode = GazeMode::kOff;
  double target_yaw_rad = 0.0;
  double yaw_rate_radps = 0.0;  ///< always finite
};

class Gaze {
 public:
  /// Validates params.
  explicit Gaze(GazeParams params);
  /// One decision (above). Non-finite inputs give a zero yaw rate (mode kOff).
  GazeDecision decide(double now_s, double yaw_rad, const Vec3& v_preferred_world_mps, const RelativeStates& states);
  const GazeParams& params() const { return params_; }

 private:
  GazeParams params_;
  std::optional<double> course_rad_;
  std::optional<double> first_s_;  // the first decision's now_s: the sweep's phase 0
};

/// a - b wrapped to (-pi, pi].
double wrap_angle(double a_minus_b_rad);

}  // namespace orcamesh::avoidance
