#pragma once
// The built-in validation of every message type of idl/, applied by every Reader before the
// service's own hook (ReaderHandlers::validate), which can only add rejections. Each check returns the reason a sample
// is malformed, or std::nullopt when it is fine. A rejected sample is counted
// (EndpointStats::rejected, last_rejection) and never reaches the service.
//
// Common rules: every floating-point field finite; stamp.nanosec < 1e9 and stamp.sec >= 0;
// frame_id as documented in the IDL for that topic, with the drone prefix equal to the
// namespace of the topic (ValidationContext::drone); a `drone` field equal to that namespace.

#include <optional>
#include <string>

#include "builtin_interfaces/msg/Time.h"
#include "geometry_msgs/msg/TwistStamped.h"
#include "nav_msgs/msg/Odometry.h"
#include "orcamesh_msgs/msg/AvoidanceStatus.h"
#include "orcamesh_msgs/msg/Detections.h"
#include "orcamesh_msgs/msg/MeshStats.h"
#include "orcamesh_msgs/msg/MocapFrame.h"
#include "orcamesh_msgs/msg/RelativeStates.h"
#include "sensor_msgs/msg/CameraInfo.h"
#include "sensor_msgs/msg/Image.h"

namespace orcamesh::mesh {

/// What a check may compare against: the namespace of the topic being read.
struct ValidationContext {
  std::string drone;  ///< "drone1", ..., or "world"
};

using Rejection = std::optional<std::string>;

/// Image: width, height in [1, 16384]; encoding one of mono8, mono16, rgb8, bgr8, rgba8, bgra8;
/// step >= width * bytes per pixel; data.size() == step * height; is_bigendian 0 or 1;
/// frame_id "<drone>/camera_optical".
Rejection check(const sensor_msgs::msg::Image& m, const ValidationContext& ctx);
/// CameraInfo: width, height >= 1; k, r, p, d finite; fx, fy (k[0], k[4]) > 0; d.size() 0 for
/// "", 5 for "plumb_bob", 8 for "rational_polynomial", 4 for "equidistant";
/// frame_id "<drone>/camera_optical".
Rejection check(const sensor_msgs::msg::CameraInfo& m, const ValidationContext& ctx);
/// Odometry: frame_id "<drone>/odom", child_frame_id "<drone>/base_link"; all finite;
/// |quaternion| within 1e-3 of 1.
Rejection check(const nav_msgs::msg::Odometry& m, const ValidationContext& ctx);
/// TwistStamped (preferred and commanded velocity): frame_id "world"; all finite.
Rejection check(const geometry_msgs::msg::TwistStamped& m, const ValidationContext& ctx);
/// Detections: frame_id "<drone>/camera_optical"; drone == ctx.drone; every detection: tag_id
/// >= 0, finite centre/corners/margin, distance_m finite and > 0.
Rejection check(const orcamesh_msgs::msg::Detections& m, const ValidationContext& ctx);
/// RelativeStates: frame_id "world"; drone == ctx.drone; every state finite, covariance
/// diagonal >= 0, age_s >= 0, track_duration_s >= 0.
Rejection check(const orcamesh_msgs::msg::RelativeStates& m, const ValidationContext& ctx);
/// AvoidanceStatus: frame_id "world"; drone == ctx.drone; mode a known MODE_* value; all
/// finite; largest_violation_mps >= 0; every plane normal of unit length within 1e-3.
Rejection check(const orcamesh_msgs::msg::AvoidanceStatus& m, const ValidationContext& ctx);
/// MocapFrame: frame_id "world"; every body named [a-z][a-z0-9_]*, finite, |q| within 1e-3 of 1.
Rejection check(const orcamesh_msgs::msg::MocapFrame& m, const ValidationContext& ctx);
/// MeshStats: drone a valid namespace.
Rejection check(const orcamesh_msgs::msg::MeshStats& m, const ValidationContext& ctx);

}  // namespace orcamesh::mesh
