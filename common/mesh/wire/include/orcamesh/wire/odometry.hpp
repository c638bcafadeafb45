#pragma once
// nav_msgs/Odometry <-> a drone's own velocity and attitude. The wire's convention
// (idl/nav_msgs/msg/Odometry.idl, REP 105): frame_id "<drone>/odom", child_frame_id
// "<drone>/base_link", orientation q_odom_base (world-aligned odom: = q_world_body), twist in
// the CHILD (body) frame; the cores want the velocity in world-aligned axes.
// The simulator's encode (world::OdometrySample, with position and covariances) is in
// orcamesh/wire/world.hpp.

#include <string_view>

#include "nav_msgs/msg/Odometry.h"
#include "orcamesh/avoidance/avoidance.hpp"
#include "orcamesh/estimation/relative_estimator.hpp"
#include "orcamesh/wire/decoded.hpp"

namespace orcamesh::wire {

/// The Odometry of drone `drone`: orientation s.q_world_body, twist.linear the body-frame
/// velocity R(q)^T v_world (q normalised), angular zero, position zero and both covariances
/// "unknown" (element 0 = -1). Throws std::invalid_argument for a bad stamp (a sender's bug).
nav_msgs::msg::Odometry encode_odometry(const estimation::OdometrySample& s, std::string_view drone);

/// The estimator's sample: stamp, q_world_body as sent, v_world = R(q / |q|) v_body.
/// Refused (never throws) only for a malformed stamp; non-finite values and non-unit
/// quaternions are the validator's and the estimator's to refuse.
Decoded<estimation::OdometrySample> decode_odometry(const nav_msgs::msg::Odometry& m);

/// The avoidance's own velocity v_i: stamp and v_world = R(q / |q|) v_body (as decode_odometry).
Decoded<avoidance::VelocitySample> decode_own_velocity(const nav_msgs::msg::Odometry& m);

}  // namespace orcamesh::wire
