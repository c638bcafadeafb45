#pragma once
// The built-in validation of every message type of idl/, applied by every Reader before the
// service's own hook (ReaderHandlers::validate), which can only add rejections. Each check returns the reason a sample
// is malformed, or std::nullopt when it is fine. A rejected sample is counted
// (EndpointStats::rejected, last_rejection) and never reaches the service.
//
// Common rules: every floating-point field finite; stamp.nanosec < 1e9 and stamp.sec >= 0
// (wire::check_stamp); frame_id as documented in the IDL for that topic, with the drone prefix
// equal to the namespace of the topic (ValidationContext::drone); a `drone` field equal to that
// namespace. Sizes, names and sequence lengths are bounded (orcamesh/wire/bounds.hpp): the
// generated serializer enforces no sequence bound, and the IDL's strings are unbounded, so
// these checks are the only ones. Every sample that passes decodes with orcamesh::wire (a
// decode refuses nothing the validator accepts, except an AvoidanceStatus mode_reason that
// names no avoidance mode: observers read that one as text). A stamp is not compared with the
// receiver's clock here (the validator has no clock; see wire::check_stamp_against_clock).

#include <optional>
#include <string>

#include "builtin_interfaces/msg/Time.h"
#include "geometry_msgs/msg/TwistStamped.h"
#include "nav_msgs/msg/Odometry.h"
#include "orcamesh/wire/decoded.hpp"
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

using Rejection = wire::Rejection;  // std::optional<std::string>

/// Image (the camera topic): wire::check_image_layout with wire::kCameraImageBounds: width,
/// height in [1, 4096]; encoding one of mono8, mono16, rgb8, bgr8, rgba8, bgra8; is_bigendian
/// 0 or 1; step >= width * bytes per pixel and a multiple of the channel size (2 for mono16);
/// data.size() == step * height <= 64 MiB; frame_id "<drone>/camera_optical".
Rejection check(const sensor_msgs::msg::Image& m, const ValidationContext& ctx);
/// CameraInfo: width, height in [1, 4096] (the camera image bound); k, r, p, d finite; fx, fy
/// (k[0], k[4]) > 0; d.size() 0 for "", 5 for "plumb_bob", 8 for "rational_polynomial", 4 for
/// "equidistant"; frame_id "<drone>/camera_optical".
Rejection check(const sensor_msgs::msg::CameraInfo& m, const ValidationContext& ctx);
/// Odometry: frame_id "<drone>/odom", child_frame_id "<drone>/base_link"; all finite;
/// |quaternion| within 1e-3 of 1.
Rejection check(const nav_msgs::msg::Odometry& m, const ValidationContext& ctx);
/// TwistStamped (preferred and commanded velocity): frame_id "world"; all finite.
Rejection check(const geometry_msgs::msg::TwistStamped& m, const ValidationContext& ctx);
/// Detections: frame_id "<drone>/camera_optical"; drone == ctx.drone; image size in [1, 4096];
/// at most wire::kMaxDetections detections; every detection: tag_id >= 0, hamming >= 0, family
/// a valid family name (<= 32 chars) and the same for every detection, other_drone "" or a
/// valid drone name (<= 32 chars) other than the observer, finite centre/corners/margin,
/// distance_m finite and > 0; image_contrast in [0, 255]; camera_blind only with no detection.
Rejection check(const orcamesh_msgs::msg::Detections& m, const ValidationContext& ctx);
/// RelativeStates: frame_id "world"; drone == ctx.drone; at most wire::kMaxStates states;
/// every state: other_drone "" or a valid drone name other than the observer, other_tag_id
/// >= -1, finite, covariance diagonal >= 0, age_s >= 0, track_duration_s >= 0; blind_cameras
/// no bit above 7.
Rejection check(const orcamesh_msgs::msg::RelativeStates& m, const ValidationContext& ctx);
/// AvoidanceStatus: frame_id "world"; drone == ctx.drone; mode a known MODE_* value;
/// mode_reason at most 128 chars; all finite; largest_violation_mps >= 0; at most
/// wire::kMaxNeighbours neighbours, each: other_drone "" or a valid drone name other than the
/// observer, other_tag_id >= -1, plane normal of unit length within 1e-3.
Rejection check(const orcamesh_msgs::msg::AvoidanceStatus& m, const ValidationContext& ctx);
/// MocapFrame: frame_id "world"; source at most 32 chars; at most wire::kMaxMocapBodies bodies,
/// each named a valid drone name, no name twice; finite, |q| within 1e-3 of 1.
Rejection check(const orcamesh_msgs::msg::MocapFrame& m, const ValidationContext& ctx);
/// MeshStats: drone a valid namespace.
Rejection check(const orcamesh_msgs::msg::MeshStats& m, const ValidationContext& ctx);

}  // namespace orcamesh::mesh
