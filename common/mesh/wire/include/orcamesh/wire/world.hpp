#pragma once
// The world's messages (target orcamesh::wire_world, for the simulator, the pilots and the
// logger; no drone service links it): motion capture, and the simulator's odometry and camera
// info. The conventions are those of orcamesh/wire/odometry.hpp and camera_info.hpp.

#include <string>
#include <string_view>
#include <vector>

#include "nav_msgs/msg/Odometry.h"
#include "orcamesh/wire/decoded.hpp"
#include "orcamesh/world/world.hpp"
#include "orcamesh_msgs/msg/MocapFrame.h"
#include "sensor_msgs/msg/CameraInfo.h"

namespace orcamesh::wire {

// ---- odometry ----------------------------------------------------------------------------------
/// The Odometry the simulator publishes for drone `drone` from its on-board sample `o`, stamped
/// stamp_s (the world's epoch + o.stamp_s): position o.p_odom_m (dead-reckoned; its
/// covariance "unknown", element 0 = -1), orientation o.q_world_body_est, twist.linear
/// o.v_body_mps (body axes), twist.angular omega_body (rad/s), twist covariance from the noise
/// parameters p (horizontal: velocity noise^2 + bias sigma^2; vertical: vertical noise^2;
/// angular 1e-4). decode_odometry (odometry.hpp) of it gives v_world = o.v_world_est_mps.
/// Throws std::invalid_argument for a bad stamp.
nav_msgs::msg::Odometry encode_odometry(const world::OdometrySample& o, std::string_view drone, double stamp_s,
                                        const world::OdometryParams& p, const world::Vec3& omega_body);

// ---- camera info -------------------------------------------------------------------------------
/// The CameraInfo of the simulator's camera (the same pinhole as vision::CameraModel, see
/// camera_info.hpp). Throws std::invalid_argument for invalid intrinsics or a bad stamp.
sensor_msgs::msg::CameraInfo encode_camera_info(const world::CameraIntrinsics& k, double stamp_s,
                                                std::string_view drone);

// ---- motion capture ----------------------------------------------------------------------------
/// A decoded MocapFrame: the frame (stamp_s = header stamp; seq is not on the wire: 0) and the
/// name of each body, in the frame's order.
struct MocapSample {
  std::string source;               ///< "sim" or the capture system's name
  std::vector<std::string> names;   ///< names[i] is bodies[i]'s drone
  world::MocapFrame frame;
};

/// The MocapFrame of `f` stamped epoch_s + f.stamp_s (the simulator's epoch; 0 when f.stamp_s
/// already is the stamp), frame "world": body i is names[i] with pose (p_world_m,
/// q_world_body), v_world_mps and omega_body_radps. Throws std::invalid_argument for a bad
/// stamp, names.size() != f.bodies.size(), more than kMaxMocapBodies bodies, an invalid or
/// repeated name, or a source longer than kMaxSourceName.
orcamesh_msgs::msg::MocapFrame encode_mocap(const world::MocapFrame& f, const std::vector<std::string>& names,
                                            std::string_view source = "sim", double epoch_s = 0.0);

/// The frame and its names. Refused (never throws) for a malformed stamp, more than
/// kMaxMocapBodies bodies, or an invalid or repeated body name. Finite values and unit
/// quaternions are the validator's to check.
Decoded<MocapSample> decode_mocap(const orcamesh_msgs::msg::MocapFrame& m);

}  // namespace orcamesh::wire
