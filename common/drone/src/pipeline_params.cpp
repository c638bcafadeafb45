#include "orcamesh/drone/pipeline_params.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "orcamesh/vision/tag_detector.hpp"
#include "orcamesh/world/camera_geometry.hpp"
#include "orcamesh/world/rig.hpp"

namespace orcamesh::drone {

static_assert(world::kMaxRigCameras == static_cast<std::size_t>(vision::kMaxRigCameras),
              "every camera the world's rig may have must be one the on-board detectors may name");

namespace {

// The on-board model of a rig camera: the pinhole of its size and horizontal field of view,
// the same formula the world renders with (world::CameraIntrinsics::from_hfov).
vision::CameraModel camera_model(const world::RigCamera& c) {
  return vision::CameraModel::from_horizontal_fov(c.width_px, c.height_px, c.hfov_deg * M_PI / 180.0);
}

}  // namespace

void PipelineParams::validate() const {
  if (drone.empty()) throw std::invalid_argument("PipelineParams.drone: must not be empty");
  detector.validate();
  for (const vision::TagDetectorParams& d : more_detectors) d.validate();
  gaze.validate();
  if (more_detectors.size() != estimator.more_cameras.size()) {
    throw std::invalid_argument("PipelineParams.more_detectors: one per camera of the estimator's rig");
  }
  estimator.validate();
  avoidance.validate();
}

PipelineParams make_pipeline_params(const world::Scenario& scenario, std::size_t index, const PipelineConfig& config) {
  config.validate();
  const world::DroneSpec& self = scenario.drones.at(index);
  PipelineParams p;
  p.drone = self.name;

  // The cameras as the simulator renders them (the camera-info topics carry the same numbers).
  const std::vector<world::RigCamera> rig = world::rig_of(scenario);
  const vision::CameraModel cam = camera_model(rig.front());

  p.detector.family = "tag36h11";
  p.detector.decimate = config.detector_decimate;
  p.detector.quad_sigma = config.detector_quad_sigma;
  p.detector.min_decision_margin = config.detector_min_margin;
  p.detector.full_frame_period = config.detector_full_frame_period;
  p.detector.blind_contrast_levels = config.detector_blind_contrast_levels;
  p.detector.camera = cam;
  p.detector.drop_unmapped_tags = true;
  double hull_offset_m = 0.0;
  int others = 0;
  for (std::size_t j = 0; j < scenario.drones.size(); ++j) {
    const world::DroneSpec& d = scenario.drones[j];
    const std::vector<world::TagSpec> tags = d.tags.empty() ? world::default_tags(j) : d.tags;
    for (const world::TagSpec& t : tags) {
      p.detector.tag_sizes_m[t.id] = d.tag_size_m;
      p.detector.tag_to_drone[t.id] = d.name;
    }
    if (j != index) {
      hull_offset_m += world::TagCubeGeometry::tag_centre_body(world::Face::front, d.tag_size_m).norm();
      ++others;
    }
  }
  if (others > 0) hull_offset_m /= others;

  estimation::EstimatorParams& e = p.estimator;
  e.own_drone = self.name;
  e.camera = cam;
  e.t_body_camera_m = rig.front().position_body_m;
  e.r_body_camera = rig.front().rotation_body_camera();
  p.gaze.enabled = config.active_yaw;
  p.gaze.scan_amplitude_rad = config.active_yaw_scan_amplitude_rad;
  p.gaze.scan_period_s = config.active_yaw_scan_period_s;
  p.gaze.attend_range_m = config.active_yaw_attend_range_m;
  p.gaze.max_rate_radps = config.active_yaw_max_rate_radps;
  p.gaze.blind_after_s = config.active_yaw_blind_after_s;
  p.gaze.image_blindness = config.active_yaw_image_blindness;
  p.gaze.attend_camera_yaw_rad.clear();
  p.gaze.attend_camera_hfov_rad.clear();
  for (const world::RigCamera& c : rig) {
    p.gaze.attend_camera_yaw_rad.push_back(c.yaw_deg * M_PI / 180.0);
    p.gaze.attend_camera_hfov_rad.push_back(c.hfov_deg * M_PI / 180.0);
  }
  for (std::size_t c = 1; c < rig.size(); ++c) {
    e.more_cameras.push_back({camera_model(rig[c]), rig[c].position_body_m, rig[c].rotation_body_camera()});
    p.more_detectors.push_back(p.detector);
    p.more_detectors.back().camera = e.more_cameras.back().camera;
  }
  // The vehicle's closed loop: a = k_v (v* - v_est) + drag v* - drag v = (k_v + drag)(v* - v).
  e.velocity_gain_per_s = scenario.dynamics.velocity_gain_per_s + scenario.dynamics.drag_per_s;
  e.command_timeout_s = scenario.dynamics.command_timeout_s;
  e.pixel_sigma_px = config.pixel_sigma_px;
  e.distance_sigma_abs_m = config.distance_sigma_abs_m;
  e.distance_sigma_rel = config.distance_sigma_rel;
  e.other_accel_psd = config.other_accel_psd;
  e.hull_offset_m = hull_offset_m;
  e.tag_normal_placement = config.tag_normal_placement;
  e.tag_normal_sigma_rad = config.tag_normal_sigma_rad;
  e.camera_blind_after_s = config.camera_blind_after_s;
  e.coast_after_s = config.coast_after_s;
  e.drop_after_s = config.drop_after_s;

  avoidance::Params& a = p.avoidance;
  a.shape = config.orca_shape;
  a.other_shape = config.orca_shape;
  a.max_speed_mps = config.max_speed_mps;
  a.time_horizon_s = config.time_horizon_s;
  a.time_step_s = 1.0 / world::first_camera_rate_hz(scenario);
  a.actuation_delay_s = scenario.dynamics.actuation_delay_s;
  a.responsibility = config.responsibility;
  a.passing_rule = config.passing_rule;
  a.avoid_in_plane = config.avoid_in_plane;
  a.avoid_in_plane_always = config.avoid_in_plane_always;
  a.coasting_margin_sigmas = config.coasting_margin_sigmas;
  a.coasting_margin_max_m = config.coasting_margin_max_m;
  a.keep_right.bias_speed_mps = config.keep_right_speed_mps;
  a.keep_right.closing_ref_mps = config.keep_right_closing_ref_mps;
  a.keep_right.max_bias_scale = config.keep_right_max_bias_scale;
  a.keep_right.target_miss = config.keep_right_target_miss;
  p.validate();
  return p;
}

}  // namespace orcamesh::drone
