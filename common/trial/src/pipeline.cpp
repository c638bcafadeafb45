#include "orcamesh/trial/pipeline.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "orcamesh/scoring/series.hpp"
#include "orcamesh/world/camera.hpp"

namespace orcamesh::trial {

using geometry::Vec3;

void PipelineParams::validate() const {
  if (drone.empty()) throw std::invalid_argument("PipelineParams.drone: must not be empty");
  detector.validate();
  estimator.validate();
  solver.validate();
  orca_shape.validate();
  if (!std::isfinite(time_horizon_s) || time_horizon_s <= 0.0) {
    throw std::invalid_argument("PipelineParams.time_horizon_s: must be finite and > 0");
  }
  if (!std::isfinite(max_speed_mps) || max_speed_mps <= 0.0) {
    throw std::invalid_argument("PipelineParams.max_speed_mps: must be finite and > 0");
  }
  if (!std::isfinite(responsibility) || responsibility <= 0.0 || responsibility > 1.0) {
    throw std::invalid_argument("PipelineParams.responsibility: must be in (0, 1]");
  }
}

PipelineParams make_pipeline_params(const world::Scenario& scenario, std::size_t index, const PipelineConfig& config) {
  config.validate();
  const world::DroneSpec& self = scenario.drones.at(index);
  PipelineParams p;
  p.drone = self.name;

  // The camera as the simulator renders it (the camera-info topic carries the same numbers).
  const world::CameraIntrinsics k = world::CameraIntrinsics::from_hfov(
      scenario.camera.width_px, scenario.camera.height_px, scenario.camera.hfov_deg * M_PI / 180.0);
  vision::CameraModel cam;
  cam.fx_px = k.fx_px;
  cam.fy_px = k.fy_px;
  cam.cx_px = k.cx_px;
  cam.cy_px = k.cy_px;
  cam.width_px = k.width_px;
  cam.height_px = k.height_px;

  p.detector.family = "tag36h11";
  p.detector.decimate = config.detector_decimate;
  p.detector.quad_sigma = config.detector_quad_sigma;
  p.detector.min_decision_margin = config.detector_min_margin;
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
  e.t_body_camera_m = scenario.camera.position_body_m;
  // The vehicle's closed loop: a = k_v (v* - v_est) + drag v* - drag v = (k_v + drag)(v* - v).
  e.velocity_gain_per_s = scenario.dynamics.velocity_gain_per_s + scenario.dynamics.drag_per_s;
  e.command_timeout_s = scenario.dynamics.command_timeout_s;
  e.pixel_sigma_px = config.pixel_sigma_px;
  e.distance_sigma_abs_m = config.distance_sigma_abs_m;
  e.distance_sigma_rel = config.distance_sigma_rel;
  e.other_accel_psd = config.other_accel_psd;
  e.hull_offset_m = hull_offset_m;
  e.coast_after_s = config.coast_after_s;
  e.drop_after_s = config.drop_after_s;

  p.solver.time_step_s = 1.0 / scenario.camera.rate_hz;
  p.orca_shape = config.orca_shape;
  p.time_horizon_s = config.time_horizon_s;
  p.max_speed_mps = config.max_speed_mps;
  p.responsibility = config.responsibility;
  p.validate();
  return p;
}

DronePipeline::DronePipeline(PipelineParams params)
    : params_((params.validate(), std::move(params))),
      detector_(params_.detector),
      estimator_(params_.estimator),
      solver_(params_.solver) {}

void DronePipeline::on_preferred(const Vec3& v_world_mps, double /*stamp_s*/) {
  if (!v_world_mps.allFinite()) return;  // counted by the shell that received it
  preferred_ = v_world_mps;
}

AvoidanceDecision DronePipeline::avoid(const estimation::Snapshot& estimate, double stamp_s) const {
  AvoidanceDecision d;
  d.stamp_s = stamp_s;
  if (!preferred_) {
    d.hover_failsafe = true;  // no pilot yet: hover
    return d;
  }
  d.v_preferred_mps = *preferred_;
  orca::AgentState self;
  self.velocity_mps = estimate.v_own_world_mps;
  self.preferred_velocity_mps = *preferred_;
  self.shape = params_.orca_shape;
  self.max_speed_mps = params_.max_speed_mps;
  self.time_horizon_s = params_.time_horizon_s;
  std::vector<orca::Neighbor> nbrs;
  nbrs.reserve(estimate.tracks.size());
  for (std::size_t k = 0; k < estimate.tracks.size(); ++k) {
    const estimation::RelativeState& t = estimate.tracks[k];
    orca::Neighbor n;
    n.p_rel_m = t.p_rel_world_m;
    n.v_rel_mps = t.v_rel_world_mps;
    n.shape = params_.orca_shape;
    n.responsibility = params_.responsibility;
    n.id = k;
    nbrs.push_back(n);
  }
  const orca::Outcome out = solver_.compute(self, nbrs);
  d.status = out.status;
  if (out.status == orca::Status::kRefused) {
    d.hover_failsafe = true;
    return d;
  }
  d.v_command_mps = out.new_velocity_mps;
  for (const orca::Constraint& c : out.constraints) {
    NeighbourDecision nd;
    nd.drone = estimate.tracks.at(c.id).drone;
    nd.constraint = c;
    nd.push_mps = scoring::correction_push(c.plane.point_mps, c.plane.normal, *preferred_);
    d.neighbours.push_back(std::move(nd));
  }
  return d;
}

PipelineUpdate DronePipeline::finish(PipelineUpdate u, double stamp_s) {
  u.estimate = estimator_.snapshot();
  u.measured.assign(u.estimate.tracks.size(), false);
  for (std::size_t k = 0; k < u.estimate.tracks.size(); ++k) {
    const estimation::RelativeState& t = u.estimate.tracks[k];
    bool found = false;
    for (auto& [name, count] : updates_) {
      if (name != t.drone) continue;
      found = true;
      u.measured[k] = t.updates > count;
      count = t.updates;
    }
    if (!found) {
      updates_.emplace_back(t.drone, t.updates);
      u.measured[k] = t.updates > 0;
    }
  }
  if (!estimator_.time_s()) return u;  // nothing estimated yet: the avoidance has no input
  AvoidanceDecision d = avoid(u.estimate, stamp_s);
  estimator_.add_command({stamp_s, d.v_command_mps});
  u.decision = std::move(d);
  return u;
}

PipelineUpdate DronePipeline::on_image(const cv::Mat& grey, double stamp_s) {
  PipelineUpdate u;
  u.detections = detector_.detect(grey, stamp_s);
  u.frame_outcome = estimator_.add_detections(*u.detections);
  return finish(std::move(u), stamp_s);
}

PipelineUpdate DronePipeline::on_odometry(const estimation::OdometrySample& s) {
  PipelineUpdate u;
  u.odometry_outcome = estimator_.add_odometry(s);
  return finish(std::move(u), s.stamp_s);
}

}  // namespace orcamesh::trial
