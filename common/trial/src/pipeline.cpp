#include "orcamesh/trial/pipeline.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "orcamesh/scoring/series.hpp"

namespace orcamesh::trial {

using geometry::Vec3;

avoidance::RelativeStates to_relative_states(const estimation::Snapshot& estimate) {
  avoidance::RelativeStates r;
  r.stamp_s = estimate.stamp_s;
  r.tracks.reserve(estimate.tracks.size());
  for (const estimation::RelativeState& t : estimate.tracks) {
    avoidance::RelativeTrack a;
    a.drone = t.drone;
    a.p_rel_world_m = t.p_rel_world_m;
    a.v_rel_world_mps = t.v_rel_world_mps;
    a.covariance = t.covariance;
    a.coasting = t.status == estimation::TrackStatus::kCoasting;
    a.age_s = t.age_s;
    r.tracks.push_back(std::move(a));
  }
  return r;
}

DronePipeline::DronePipeline(PipelineParams params)
    : params_((params.validate(), std::move(params))),
      detector_(params_.detector),
      estimator_(params_.estimator),
      avoidance_(params_.avoidance) {}

void DronePipeline::on_preferred(const Vec3& v_world_mps, double stamp_s) {
  avoidance_.on_preferred({stamp_s, v_world_mps});  // bad samples are counted by the core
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
  if (!estimator_.time_s()) return u;  // the estimator publishes nothing before its first sample
  avoidance_.on_relative_states(to_relative_states(u.estimate));
  const avoidance::Decision d = avoidance_.update(stamp_s);
  estimator_.add_command({stamp_s, d.cmd_velocity_mps});
  AvoidanceDecision out;
  out.stamp_s = d.stamp_s;
  out.mode = d.mode;
  out.v_preferred_mps = d.preferred_velocity_mps;
  out.v_command_mps = d.cmd_velocity_mps;
  out.feasible = d.feasible;
  for (const avoidance::NeighborStatus& n : d.neighbors) {
    NeighbourDecision nd;
    nd.drone = n.drone;
    nd.constraint = n.constraint;
    nd.push_mps = scoring::correction_push(n.constraint.plane.point_mps, n.constraint.plane.normal,
                                           d.preferred_velocity_mps);
    out.neighbours.push_back(std::move(nd));
  }
  u.decision = std::move(out);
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
  avoidance_.on_odometry({s.stamp_s, s.v_world_mps});
  return finish(std::move(u), s.stamp_s);
}

}  // namespace orcamesh::trial
