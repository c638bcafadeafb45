#include "orcamesh/trial/pipeline.hpp"

#include <algorithm>
#include <utility>

#include "orcamesh/node/relative_states.hpp"
#include "orcamesh/scoring/series.hpp"

namespace orcamesh::trial {

using geometry::Vec3;

DroneControlPath::DroneControlPath(const PipelineParams& params, const drone::NodeParams& nodes,
                                   DeliveryParams delivery, std::uint64_t seed)
    : nodes_((params.validate(), nodes)),
      delivery_(delivery, seed),
      detector_(nodes_.detector),
      estimator_(nodes_.estimator),
      avoidance_(nodes_.avoidance) {
  for (const node::DetectorNodeParams& d : nodes_.more_detectors) more_detectors_.emplace_back(d);
}

void DroneControlPath::send(double arrival_s, Payload p) {
  double& last = last_arrival_[p.index()];
  arrival_s = std::max(arrival_s, last);
  last = arrival_s;
  queue_.push({arrival_s, seq_++, std::move(p)});
}

void DroneControlPath::image(const cv::Mat& grey, double stamp_s, int camera) {
  send(stamp_s + delivery_.delay(delivery_.params().image), ImageIn{grey.clone(), stamp_s, camera});
}

void DroneControlPath::odometry(const estimation::OdometrySample& s) {
  const DeliveryParams& d = delivery_.params();
  send(s.stamp_s + delivery_.delay(d.odometry), OdometryAtEstimator{s});
  send(s.stamp_s + delivery_.delay(d.odometry), OdometryAtAvoidance{{s.stamp_s, s.v_world_mps}, geometry::yaw_of(s.q_world_body)});
}

void DroneControlPath::preferred(const Vec3& v_world_mps, double stamp_s) {
  send(stamp_s + delivery_.delay(delivery_.params().preferred), PreferredIn{{stamp_s, v_world_mps}});
}

void DroneControlPath::decided(const node::AvoidanceOutput& out, double now_s, ControlPathEvents& events) {
  const avoidance::Decision& d = out.decision;
  AvoidanceDecision a;
  a.stamp_s = out.stamp_s;
  a.mode = d.mode;
  a.cause = out.cause;
  a.v_preferred_mps = d.preferred_velocity_mps;
  a.v_command_mps = d.cmd_velocity_mps;
  a.feasible = d.feasible;
  for (const avoidance::NeighborStatus& n : d.neighbors) {
    NeighbourDecision nd;
    nd.drone = n.drone;
    nd.constraint = n.constraint;
    nd.push_mps =
        scoring::correction_push(n.constraint.plane.point_mps, n.constraint.plane.normal, d.preferred_velocity_mps);
    a.neighbours.push_back(std::move(nd));
  }
  events.decisions.push_back(std::move(a));
  const DeliveryParams& p = delivery_.params();
  send(now_s + delivery_.delay(p.command), CommandAtVehicle{out.stamp_s, d.cmd_velocity_mps, out.yaw_rate_radps});
  send(now_s + delivery_.delay(p.command), CommandAtEstimator{out.stamp_s, d.cmd_velocity_mps});
}

void DroneControlPath::deliver(Pending p, ControlPathEvents& events) {
  const double now = p.arrival_s;
  const DeliveryParams& d = delivery_.params();
  if (auto* img = std::get_if<ImageIn>(&p.payload)) {
    node::DetectorNode& detector =
        img->camera == 0 ? detector_ : more_detectors_.at(static_cast<std::size_t>(img->camera - 1));
    if (std::optional<vision::DetectionFrame> f = detector.on_image(img->grey, img->stamp_s, now)) {
      events.frames.push_back(*f);
      send(now + d.detect_s + delivery_.delay(d.detections), FrameIn{std::move(*f)});
    }
  } else if (auto* fr = std::get_if<FrameIn>(&p.payload)) {
    if (auto out = estimator_.on_detections(fr->frame, now)) {
      send(now + delivery_.delay(d.states), StatesIn{out->states});
      ControlPathEvents::Estimate e{std::move(out->states), {}};
      events.estimates.push_back(std::move(e));
    }
  } else if (auto* oe = std::get_if<OdometryAtEstimator>(&p.payload)) {
    if (auto out = estimator_.on_odometry(oe->s, now)) {
      send(now + delivery_.delay(d.states), StatesIn{out->states});
      events.estimates.push_back({std::move(out->states), {}});
    }
  } else if (auto* ce = std::get_if<CommandAtEstimator>(&p.payload)) {
    estimator_.on_command({ce->stamp_s, ce->v}, now);
  } else if (auto* st = std::get_if<StatesIn>(&p.payload)) {
    if (auto out = avoidance_.on_relative_states(node::to_relative_states(st->states), now)) decided(*out, now, events);
  } else if (auto* oa = std::get_if<OdometryAtAvoidance>(&p.payload)) {
    avoidance_.on_odometry(oa->s, now, oa->yaw_rad);
  } else if (auto* pr = std::get_if<PreferredIn>(&p.payload)) {
    avoidance_.on_preferred(pr->s, now);
  } else if (auto* cv = std::get_if<CommandAtVehicle>(&p.payload)) {
    events.commands_at_vehicle.emplace_back(cv->stamp_s, cv->v);
    if (nodes_.avoidance.gaze.enabled) events.yaw_rates_at_vehicle.emplace_back(cv->stamp_s, cv->yaw_rate_radps);
  }
  // The service wakes on every input, and checks whether it must decide on its own.
  if (auto out = avoidance_.poll(now)) decided(*out, now, events);
}

ControlPathEvents DroneControlPath::run_until(double t_s) {
  ControlPathEvents events;
  while (!queue_.empty() && queue_.top().arrival_s <= t_s + 1e-12) {
    Pending p = queue_.top();
    queue_.pop();
    deliver(std::move(p), events);
  }
  if (auto out = avoidance_.poll(t_s)) decided(*out, t_s, events);
  // Which tracks a detection updated since the previous publication (the logger's `measured`).
  for (ControlPathEvents::Estimate& e : events.estimates) {
    e.measured.assign(e.states.tracks.size(), false);
    for (std::size_t k = 0; k < e.states.tracks.size(); ++k) {
      const estimation::RelativeState& t = e.states.tracks[k];
      auto it = std::find_if(updates_.begin(), updates_.end(), [&](const auto& u) { return u.first == t.drone; });
      if (it == updates_.end()) {
        updates_.emplace_back(t.drone, t.updates);
        e.measured[k] = t.updates > 0;
      } else {
        e.measured[k] = t.updates > it->second;
        it->second = t.updates;
      }
    }
  }
  return events;
}

}  // namespace orcamesh::trial
