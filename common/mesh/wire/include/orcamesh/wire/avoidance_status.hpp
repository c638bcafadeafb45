#pragma once
// orcamesh_msgs/AvoidanceStatus <-> avoidance::Decision: what one drone's avoidance decided and
// why, per update (for observers: the logger's dance and non-cooperation criteria).
//
// mode (MODE_*) and mode_reason carry avoidance::Mode: kAvoiding is MODE_NORMAL, or
// MODE_PASSTHROUGH when there is no neighbour; every hover mode is MODE_HOVER_FAILSAFE; and
// mode_reason is avoidance::to_string(mode) ("avoiding", "hover_no_odometry", ...).
// On the wire per neighbour: other_drone, other_tag_id (-1: not known to the avoidance), u,
// the plane (point, unit normal), active, violation_mps. Not on the wire, so default after
// decode: NeighborStatus::coasting, keep_right and margin_m, Constraint::id, branch, side_rule_used,
// in_velocity_obstacle, and Decision::orca_preferred_velocity_mps (v_pref_world is the pilot's).

#include <string_view>

#include "orcamesh/avoidance/avoidance.hpp"
#include "orcamesh/wire/decoded.hpp"
#include "orcamesh_msgs/msg/AvoidanceStatus.h"

namespace orcamesh::wire {

/// The status of drone `observer`'s decision (stamped d.stamp_s, frame "world"). Throws
/// std::invalid_argument (a sender's bug) for a bad stamp, an invalid observer, more than
/// kMaxNeighbours neighbours, or a neighbour whose drone is neither "" nor a valid drone name.
orcamesh_msgs::msg::AvoidanceStatus encode_status(const avoidance::Decision& d, std::string_view observer);

/// The decision. Refused (never throws) for a malformed stamp, more than kMaxNeighbours
/// neighbours, a mode_reason that names no avoidance::Mode, or a mode byte that does not
/// match it (see above).
Decoded<avoidance::Decision> decode_status(const orcamesh_msgs::msg::AvoidanceStatus& m);

}  // namespace orcamesh::wire
