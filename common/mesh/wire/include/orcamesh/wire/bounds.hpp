#pragma once
// The ranges of the wire: how long names and sequences may be, how large an image, and the
// frame names of the Header convention (idl/std_msgs/msg/Header.idl). The mesh validator and
// the conversions read them from here, so each range is written once.
//
// Sequences: the bounds of orcamesh_msgs are in the IDL (<Type>_Constants::MAX_*), read below.
// fastddsgen 2.3 does not enforce a sequence bound when serialising or deserialising, so the
// validator checks them. Strings are unbounded in the IDL (fastddsgen 2.3 turns string<N> into
// a fixed_string that silently truncates on both sides, so an oversized name could not even be
// seen) and bounded here. The ROS 2 types (sensor_msgs, geometry_msgs, nav_msgs) keep their
// layout; where a ROS field is unbounded on the wire (Image.data, CameraInfo.d, frame ids), the
// validator bounds it.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "orcamesh_msgs/msg/AvoidanceStatus.h"
#include "orcamesh_msgs/msg/Detections.h"
#include "orcamesh_msgs/msg/MocapFrame.h"
#include "orcamesh_msgs/msg/RelativeStates.h"

namespace orcamesh::wire {

// ---- sequences (from the IDL) ------------------------------------------------------------------
/// Detections per frame (Detections.detections).
inline constexpr std::size_t kMaxDetections = orcamesh_msgs::msg::Detections_Constants::MAX_DETECTIONS;
/// Tracked drones per message (RelativeStates.states); the estimator's max_tracks is <= 64.
inline constexpr std::size_t kMaxStates = orcamesh_msgs::msg::RelativeStates_Constants::MAX_STATES;
/// ORCA neighbours per status (AvoidanceStatus.neighbours).
inline constexpr std::size_t kMaxNeighbours = orcamesh_msgs::msg::AvoidanceStatus_Constants::MAX_NEIGHBOURS;
/// Bodies per motion-capture frame (MocapFrame.bodies).
inline constexpr std::size_t kMaxMocapBodies = orcamesh_msgs::msg::MocapFrame_Constants::MAX_BODIES;

// ---- strings -----------------------------------------------------------------------------------
/// A drone name (Detections.drone, TagDetection.other_drone, MocapBody.name, ...): 1 to 32
/// characters [a-z][a-z0-9_]*, the topic namespace rule with a length.
inline constexpr std::size_t kMaxDroneName = 32;
/// A tag family name (TagDetection.family, e.g. "tagStandard41h12"): 1 to 32 of [A-Za-z0-9_].
inline constexpr std::size_t kMaxFamilyName = 32;
/// AvoidanceStatus.mode_reason: at most 128 characters.
inline constexpr std::size_t kMaxModeReason = 128;
/// MocapFrame.source: at most 32 characters.
inline constexpr std::size_t kMaxSourceName = 32;

/// True for a drone name as above ("world" passes too: it is a valid namespace).
bool is_valid_drone_name(std::string_view name);
/// True for a tag family name as above.
bool is_valid_family_name(std::string_view name);

// ---- images ------------------------------------------------------------------------------------
/// Largest image a topic accepts. The camera topic's bound (kCameraImageBounds) fits real
/// cameras: 4096 x 4096 px covers 4K UHD (3840 x 2160) and 12 MP machine-vision sensors
/// (4096 x 3000); 64 MiB is 4096 x 4096 x 4 bytes (bgra8), so row padding fits too. The
/// AR.Drone's camera is 640 x 360 mono8 (230 KB).
struct ImageBounds {
  std::uint32_t max_width_px = 4096;
  std::uint32_t max_height_px = 4096;
  std::uint64_t max_bytes = 64ull << 20;  ///< data.size() (step * height)
};
inline constexpr ImageBounds kCameraImageBounds{};

// ---- camera health (Detections.image_contrast, RelativeStates.blind_cameras) ------------------
/// A frame's contrast, grey levels: in [0, 255]; false for NaN and infinities.
inline constexpr bool image_contrast_ok(double grey_levels) { return grey_levels >= 0.0 && grey_levels <= 255.0; }
/// Cameras a rig may have (vision::kMaxRigCameras, checked in detections.cpp): blind_cameras has
/// a bit per camera and none above.
inline constexpr int kRigCameraBits = 8;
inline constexpr bool blind_cameras_ok(std::uint32_t bits) { return (bits >> kRigCameraBits) == 0U; }

// ---- frames (idl/std_msgs/msg/Header.idl) --------------------------------------------------------
inline constexpr std::string_view kWorldFrame = "world";
/// "<drone>/camera_optical": camera optical frame (z forward, x right, y down).
std::string camera_frame(std::string_view drone);
/// "<drone>/odom": world-aligned frame of the drone's own odometry.
std::string odom_frame(std::string_view drone);
/// "<drone>/base_link": body frame (x forward, y left, z up).
std::string base_frame(std::string_view drone);

}  // namespace orcamesh::wire
