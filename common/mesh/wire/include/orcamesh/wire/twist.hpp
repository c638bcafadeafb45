#pragma once
// geometry_msgs/TwistStamped <-> a stamped world-aligned velocity: rt/<drone>/preferred_velocity
// (pilot -> avoidance) and rt/<drone>/cmd_velocity (avoidance -> flight controller, estimator).
// The wire's convention (idl/geometry_msgs/msg/TwistStamped.idl): frame_id "world",
// twist.linear in world axes (m/s), twist.angular = (0, 0, yaw rate) (rad/s about world z:
// the avoidance's active yaw, avoidance/gaze.hpp; zero without it).

#include "geometry_msgs/msg/TwistStamped.h"
#include "orcamesh/avoidance/avoidance.hpp"
#include "orcamesh/estimation/relative_estimator.hpp"
#include "orcamesh/wire/decoded.hpp"

namespace orcamesh::wire {

/// A preferred or commanded velocity, and the commanded yaw rate (rad/s; 0: none). Throws
/// std::invalid_argument for a bad stamp.
geometry_msgs::msg::TwistStamped encode_velocity(const avoidance::VelocitySample& v, double yaw_rate_radps = 0.0);
/// The yaw rate of a command (angular.z), rad/s. Refused for a malformed stamp or a non-finite
/// or non-zero angular.x / angular.y (not this wire's convention).
Decoded<double> decode_yaw_rate(const geometry_msgs::msg::TwistStamped& m);
/// The avoidance's (and the simulator's) velocity sample. Refused only for a malformed stamp.
Decoded<avoidance::VelocitySample> decode_velocity(const geometry_msgs::msg::TwistStamped& m);

/// A commanded velocity as the estimator's model reads it (v_i*); same wire as encode_velocity.
geometry_msgs::msg::TwistStamped encode_command(const estimation::CommandSample& c);
/// The estimator's command sample. Refused only for a malformed stamp.
Decoded<estimation::CommandSample> decode_command(const geometry_msgs::msg::TwistStamped& m);

}  // namespace orcamesh::wire
