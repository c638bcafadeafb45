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
//      coasting. A camera judged blind (below) is passed over for the next least turn, unless
//      every camera is.
//   2. Scan: with no track to attend, sweep around the course: target = course + A tri(t / T),
//      tri a triangle wave in [-1, 1] with tri(0) = 0, t = now_s minus the first decision's (so a
//      drone sweeps alike on any clock: wall time in the mesh, world time in process),
//      A = scan_amplitude_rad, T = scan_period_s.
//      The course is the heading of the preferred velocity when its horizontal speed is at
//      least min_course_speed_mps, else the last such course (the start heading at first).
// Blind cameras: a camera can stay blind for a whole flight (back-lit by the sun, a dirty lens),
// and a gaze that keeps centring a lost track in it never measures the track again. Each
// decision looks at every camera's view from the states alone (no camera health crosses the
// mesh): a track within attend_range_m whose horizontal bearing lies inside the inner
// blind_view_fraction of the camera's half field of view. If such a track is tracked (not
// coasting), the camera sees: its blind time is reset to 0. Else, if such a track is coasting,
// the camera's blind time grows by the time since the previous decision (at most 0.2 s a step, so
// a stalled caller does not blind a camera at once). At blind_after_s or more the camera is
// blind, until a tracked track lies in its inner view again. Only the inner part of the view
// counts, so a track in the small overlap of two cameras, seen by the other, does not clear a
// blind one. blind_after_s = 0 never judges a camera blind (the gaze before this rule).
// Cameras blind by their images (image_blindness; off by default, the gaze before it): a
// camera that never had a drone in view is never judged blind by the rule above, yet a
// back-lit one cannot see the drone that comes (issue 15, swap_8: 17 of 28 pairs in contact
// had a back-lit camera). With image_blindness a camera is also blind while the states say so
// (RelativeStates::blind_cameras: its frames held no tag and too little contrast for one, for
// the estimator's camera_blind_after_s), and the sweep of step 2 is turned so that the seeing
// camera mounted nearest the front looks where the camera mounted nearest the front of all
// would: target = course - (y_seeing - y_lead) + A tri(t / T). A camera blind by either rule
// (its images, or a lost track in its view) moves the sweep so. A drone whose forward camera is
// back-lit thus flies with a side camera ahead, and still watches where the others come from.
// With the leading camera seeing (or every one blind) the sweep is the course's, as before. The
// velocity is untouched, as always.
// Yaw-rate command = clamp(r + gain_per_s * wrap(target - yaw), +-max_rate_radps), r the sweep's
// own rate (+-4 A / T) while scanning, 0 while attending: fed forward, so the heading follows
// the sweep to its amplitude instead of trailing it by r / gain.
// The velocity command is not touched: ORCA and the pilot act in world-aligned axes, so the
// course is kept while the drone turns (world::YawLoop).
//
// Value type, deterministic; disabled (enabled = false, the default) it always returns 0 and
// the drone's yaw is never commanded, as in the paper.

#include <cmath>
#include <cstddef>
#include <cstdint>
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
  /// Horizontal fields of view of those cameras (rad, each in (0, pi)), one per mounting yaw.
  std::vector<double> attend_camera_hfov_rad{92.0 * M_PI / 180.0};
  /// A camera with a lost track in view this long and none tracked there is blind (above), s,
  /// [0, 60]; 0: never.
  double blind_after_s = 1.0;
  /// The inner part of a camera's half field of view that judges it (above), (0, 1].
  double blind_view_fraction = 0.8;
  /// Also take the states' image-judged blind cameras, and sweep with the seeing camera nearest
  /// the front when the leading one is blind by either rule (above). false: the gaze without it.
  bool image_blindness = false;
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
  /// Whether camera c (an index of attend_camera_yaw_rad) is judged blind now: by the rule of
  /// lost tracks, or (image_blindness) by the last decision's states.
  bool camera_blind(std::size_t c) const;

 private:
  GazeParams params_;
  std::optional<double> course_rad_;
  std::optional<double> first_s_;  // the first decision's now_s: the sweep's phase 0
  std::optional<double> last_s_;   // the previous decision's now_s
  std::vector<double> blind_s_;    // per camera: time with a lost track in view, none tracked
  std::uint32_t image_blind_ = 0;  // the last decision's states' blind_cameras (image_blindness)
  void judge_cameras(double now_s, double yaw_rad, const RelativeStates& states);
  // How far the sweep turns for blind cameras (image_blindness; 0 otherwise), rad.
  double sweep_camera_yaw() const;
};

/// a - b wrapped to (-pi, pi].
double wrap_angle(double a_minus_b_rad);

}  // namespace orcamesh::avoidance
