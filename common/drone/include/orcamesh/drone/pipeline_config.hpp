#pragma once
// The per-drone control-path settings (YAML section `pipeline:` of a scenario or experiment
// file), with documented defaults. Everything else of the cores' Params comes from the scenario
// (camera intrinsics, camera mount, tag ids and sizes, vehicle lag), see make_pipeline_params
// (pipeline_params.hpp).

#include <string>

#include "orcamesh/avoidance/avoidance.hpp"
#include "orcamesh/avoidance/gaze.hpp"
#include "orcamesh/avoidance/keep_right.hpp"
#include "orcamesh/geometry/geometry.hpp"
#include "orcamesh/node/estimator_node.hpp"

namespace orcamesh::config {
class Node;
}

namespace orcamesh::drone {

struct PipelineConfig {
  // Detector (vision::TagDetectorParams)
  double detector_decimate = 1.0;        ///< [1, 8]; 1 keeps small (far) tags
  double detector_quad_sigma = 0.0;      ///< [0, 5]
  double detector_min_margin = 20.0;     ///< [0, 255]
  /// [1, 30] (integer): search the whole image every k-th frame and only windows around the
  /// tags of the previous frame in between (vision::TagDetectorParams::full_frame_period).
  /// 3: a drone entering the view is reported within 2 frames (67 ms at 30 Hz); 1 = the whole
  /// image every frame.
  int detector_full_frame_period = 3;
  /// A frame with no tag and a contrast below this many grey levels is judged blind
  /// (vision::TagDetectorParams::blind_contrast_levels, "Camera health"), [0, 255]; 0: never.
  double detector_blind_contrast_levels = 20.0;

  // Estimator (estimation::EstimatorParams; defaults there unless set here)
  double pixel_sigma_px = 2.0;           ///< (0, 100]
  double distance_sigma_abs_m = 0.05;    ///< [0, 10]
  double distance_sigma_rel = 0.05;      ///< [0, 1]
  double other_accel_psd = 1.0;          ///< (0, 100], the paper's M
  double coast_after_s = 0.2;            ///< > 0
  double drop_after_s = 3.0;             ///< > coast_after_s
  /// Place a seen drone behind each tag along the tag's own normal, estimated from its corners
  /// (estimation::EstimatorParams::tag_normal_placement, "Tags by their normals"), instead of
  /// along the line of sight. YAML `tag_normal_placement: true | false`; false (the paper's
  /// model) by default. A sensing option may set it (trial/experiment.hpp). Issue 15, swap_8
  /// kept level: the tracks' position error at 0.5-1.5 m a third to a half lower, the contacts
  /// not fewer (6 in 1000; tests/experiments/results_scale/level_1000/normals/).
  bool tag_normal_placement = false;
  /// That normal's uncertainty, rad (EstimatorParams::tag_normal_sigma_rad), (0, 1].
  double tag_normal_sigma_rad = 0.1;
  /// A camera judged blind by its frames this long in a row is reported blind on relative_states
  /// (estimation::EstimatorParams::camera_blind_after_s), s, [0, 60]; 0: never.
  double camera_blind_after_s = 0.5;

  // Avoidance (avoidance::Params; the defaults are that core's)
  /// ORCA ellipsoid of each drone, larger than the contact ellipsoid: the paper's "slightly
  /// larger bounding radius" that absorbs the vehicles' lag, elongated along z against flying
  /// in another's downwash. Radius (0, 5], half height (0, 5].
  geometry::Ellipsoid orca_shape{0.45, 0.9};
  double time_horizon_s = 3.0;           ///< ORCA tau, (0, 60]
  double max_speed_mps = 2.0;            ///< speed ball, (0, 10]
  double responsibility = 0.5;           ///< share of the avoidance, (0, 1]: 0.5 reciprocal
  /// The passing rule on top of ORCA (avoidance/keep_right.hpp). YAML `passing_rule: plain |
  /// keep_right`; plain (the paper's ORCA) by default, so Table I is flown as the paper did.
  avoidance::PassingRule passing_rule = avoidance::PassingRule::kPlain;
  /// keep_right: the sideways speed it adds to the preferred velocity while engaged, (0, 2] m/s,
  /// before the growth with the closing speed below (avoidance::KeepRightParams::bias_speed_mps).
  /// YAML `keep_right_speed_mps`.
  double keep_right_speed_mps = avoidance::KeepRightParams{}.bias_speed_mps;
  /// keep_right: the bias grows with the closing speed beyond this (m/s; 0: off) up to
  /// keep_right_max_bias_scale times (avoidance::KeepRightParams::closing_ref_mps,
  /// max_bias_scale). YAML `keep_right_closing_ref_mps` [0, 10], `keep_right_max_bias_scale` [1, 5].
  double keep_right_closing_ref_mps = avoidance::KeepRightParams{}.closing_ref_mps;
  double keep_right_max_bias_scale = avoidance::KeepRightParams{}.max_bias_scale;
  /// keep_right: the predicted normalised miss the bias steers for (avoidance::KeepRightParams::
  /// target_miss), [1, 1.5] (at most the rule's engage_miss). YAML `keep_right_target_miss`.
  double keep_right_target_miss = avoidance::KeepRightParams{}.target_miss;
  /// Avoid in the horizontal plane whenever ORCA allows it (avoidance::Params::avoid_in_plane).
  /// YAML `avoid_in_plane: true | false`; false (the paper's 3-D ORCA) by default. A sensing
  /// option may set it (trial/experiment.hpp): front_sides_active_yaw_level.yaml does. Issue 15,
  /// swap_8 with front_sides and keep right, seeds 1-30: 4 trials with contact against 8 without
  /// it (none of the 8; the crowd still leaves the plane when its slice is empty); with the gaze
  /// too, 3 of seeds 1-600 against 7 without it (tests/experiments/results_scale/level_1000/).
  bool avoid_in_plane = false;
  /// Never leave the plane (avoidance::Params::avoid_in_plane_always): YAML
  /// `avoid_in_plane_always: true | false`, false by default; true implies avoid_in_plane.
  /// Issue 15, swap_8: worse than avoid_in_plane alone (7 trials with contact in seeds 1-800
  /// against 3; tests/experiments/results_scale/level_1000/planar/).
  bool avoid_in_plane_always = false;
  /// A coasting track is avoided as a larger drone: other_shape grown by this many standard
  /// deviations of its predicted position, each semi-axis by at most coasting_margin_max_m
  /// (avoidance::Params::coasting_margin_sigmas, _max_m). YAML `coasting_margin_sigmas` [0, 10]
  /// (0, the paper's fixed shape, by default), `coasting_margin_max_m` [0, 10]. A sensing option
  /// may set both (trial/experiment.hpp). Issue 15, swap_8 kept level: worse with it (4 trials
  /// with contact in seeds 1-200 against 1; tests/experiments/results_scale/level_1000/margin/).
  double coasting_margin_sigmas = avoidance::Params{}.coasting_margin_sigmas;
  double coasting_margin_max_m = avoidance::Params{}.coasting_margin_max_m;

  // Active perception (avoidance/gaze.hpp): the drone turns its yaw to scan about its course
  // and to keep the nearest track (coasting first) in a camera's centre. YAML `active_yaw:
  // true | false` (false by default: the paper's drones never yaw) and the gaze's parameters
  // (defaults avoidance::GazeParams'): `active_yaw_scan_amplitude_rad` [0, pi],
  // `active_yaw_scan_period_s` (0, 60], `active_yaw_attend_range_m` [0, 100],
  // `active_yaw_max_rate_radps` (0, 6], `active_yaw_blind_after_s` [0, 60] (a camera with a lost
  // track in view this long, none tracked there, is passed over; 0: never). The cameras to
  // centre a track in, and their fields of view, are the rig's. `active_yaw_image_blindness:
  // true | false` (false by default): cameras the states report blind by their images are passed
  // over too, and the sweep looks along the course with the seeing camera nearest the front
  // (avoidance::GazeParams::image_blindness). A sensing option may set it (trial/experiment.hpp).
  bool active_yaw = false;
  double active_yaw_scan_amplitude_rad = avoidance::GazeParams{}.scan_amplitude_rad;
  double active_yaw_scan_period_s = avoidance::GazeParams{}.scan_period_s;
  double active_yaw_attend_range_m = avoidance::GazeParams{}.attend_range_m;
  double active_yaw_max_rate_radps = avoidance::GazeParams{}.max_rate_radps;
  double active_yaw_blind_after_s = avoidance::GazeParams{}.blind_after_s;
  bool active_yaw_image_blindness = avoidance::GazeParams{}.image_blindness;

  /// When the estimator publishes relative states (node/estimator_node.hpp): inputs (after
  /// every applied frame and odometry sample: 90 Hz with the paper's sensors) or frames (after
  /// every applied frame, and on odometry only while frames are missing: 30 Hz). YAML
  /// `states_on: inputs | frames`. The mesh's estimator and the in-process runner both read it.
  node::StatesOn states_on = node::StatesOn::kInputs;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Reads the `pipeline:` section: keys as the fields above, except orca_shape, which is
/// `orca_radius_m` and `orca_half_height_m` (every key optional; unknown keys are left for the caller's
/// reject_unknown_keys()). Throws config::ConfigError naming the key.
PipelineConfig pipeline_config_from_yaml(const config::Node& node);

/// The `pipeline:` section's body (a block map, keys at column 0) that pipeline_config_from_yaml
/// reads back to an equal PipelineConfig: every key written, numbers in their shortest exact form.
/// Throws std::invalid_argument (validate()) for a bad config.
std::string pipeline_config_to_yaml(const PipelineConfig& config);

}  // namespace orcamesh::drone
