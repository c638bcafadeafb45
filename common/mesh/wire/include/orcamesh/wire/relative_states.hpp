#pragma once
// orcamesh_msgs/RelativeStates <-> the estimator's estimate of every drone it tracks
// (estimation::Snapshot, the writer's side) and the avoidance's input
// (avoidance::RelativeStates, the reader's side).
//
// On the wire per tracked drone: other_drone, other_tag_id (-1 unknown), p_rel and v_rel
// (world axes), their 6x6 covariance (row-major), tracked (= not coasting), age_s and
// track_duration_s; per message: the stamp, the observer and the blind cameras (bits 0-7).
// Not on the wire, so default after
// decode_snapshot: Snapshot::v_own_world_mps, v_own_covariance, RelativeState::v_other_world_mps
// and updates; born_s comes back as stamp - track_duration_s.

#include <map>
#include <string>
#include <string_view>

#include "orcamesh/avoidance/avoidance.hpp"
#include "orcamesh/estimation/relative_estimator.hpp"
#include "orcamesh/wire/decoded.hpp"
#include "orcamesh_msgs/msg/RelativeStates.h"

namespace orcamesh::wire {

/// The estimator's states of drone `observer`: tracked = (status == kTracked),
/// track_duration_s = max(0, stamp - born_s), other_tag_id = tag_of[drone] or -1. Throws
/// std::invalid_argument (a sender's bug) for a bad stamp, an invalid observer, more than
/// kMaxStates tracks, a blind camera above bit 7, or a track whose drone is neither "" nor a
/// valid name other than the observer.
orcamesh_msgs::msg::RelativeStates encode_relative_states(const estimation::Snapshot& s, std::string_view observer,
                                                          const std::map<std::string, int>& tag_of = {});
/// The same from the avoidance's type (track_duration_s 0, other_tag_id -1; tests and peers).
orcamesh_msgs::msg::RelativeStates encode_relative_states(const avoidance::RelativeStates& s,
                                                          std::string_view observer);

/// The avoidance's input: per state drone, p_rel, v_rel, covariance, coasting = !tracked, age.
/// Refused (never throws) for a malformed stamp, more than kMaxStates states, a blind camera
/// above bit 7, or an other_drone that is neither "" nor a valid drone name other than the observer (m.drone).
/// Finite values, covariance and ages are the validator's and the avoidance's to check.
Decoded<avoidance::RelativeStates> decode_relative_states(const orcamesh_msgs::msg::RelativeStates& m);
/// The estimator's view of the same sample (see above for what the wire does not carry).
Decoded<estimation::Snapshot> decode_snapshot(const orcamesh_msgs::msg::RelativeStates& m);

}  // namespace orcamesh::wire
