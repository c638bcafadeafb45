#include "orcamesh/node/relative_states.hpp"

#include <utility>

namespace orcamesh::node {

avoidance::RelativeStates to_relative_states(const estimation::Snapshot& estimate) {
  avoidance::RelativeStates r;
  r.stamp_s = estimate.stamp_s;
  r.blind_cameras = estimate.blind_cameras;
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

}  // namespace orcamesh::node
