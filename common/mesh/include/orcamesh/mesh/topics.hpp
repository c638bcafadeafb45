#pragma once
// Topic names. DDS topics follow ROS 2's convention: "rt/<namespace>/<topic>", so a ROS 2 tool
// sees them as /<namespace>/<topic>.

#include <cstddef>
#include <string>
#include <string_view>

namespace orcamesh::mesh::topics {

// Relative topic names (see ../shared/DESIGN.md for writer, readers, rate and QoS kind).
inline constexpr std::string_view camera_image = "camera/image";              // sensor_msgs Image, QosKind::sensor
inline constexpr std::string_view camera_info = "camera/camera_info";         // sensor_msgs CameraInfo, QosKind::status
inline constexpr std::string_view odometry = "odometry";                      // nav_msgs Odometry, QosKind::sensor + deadline
inline constexpr std::string_view detections = "detections";                  // orcamesh_msgs Detections, QosKind::control
inline constexpr std::string_view relative_states = "relative_states";        // orcamesh_msgs RelativeStates, QosKind::control
inline constexpr std::string_view preferred_velocity = "preferred_velocity";  // geometry_msgs TwistStamped, QosKind::input
inline constexpr std::string_view cmd_velocity = "cmd_velocity";              // geometry_msgs TwistStamped, QosKind::control
inline constexpr std::string_view avoidance_status = "avoidance/status";      // orcamesh_msgs AvoidanceStatus, QosKind::status
inline constexpr std::string_view mesh_stats = "mesh/stats";                  // orcamesh_msgs MeshStats, QosKind::status
inline constexpr std::string_view mocap = "mocap";                            // orcamesh_msgs MocapFrame under "world", QosKind::control

/// The image and camera-info topics of camera `c` (named `name`) of a drone's rig
/// (world/rig.hpp): camera 0 keeps camera/image and camera/camera_info, the single camera's
/// topics that ROS 2 clients and tools read; camera c >= 1 is camera/<name>/image and
/// camera/<name>/camera_info.
std::string rig_camera_image(std::size_t c, std::string_view name);
std::string rig_camera_info(std::size_t c, std::string_view name);

/// The namespace of world-level topics (motion capture): rt/world/mocap.
inline constexpr std::string_view world = "world";

/// True for a valid namespace: [a-z][a-z0-9_]* (e.g. "drone1", "world").
bool is_valid_namespace(std::string_view ns);
/// True for a valid relative topic: segments [a-z0-9_]+ separated by single '/'.
bool is_valid_topic(std::string_view topic);

/// "rt/<ns>/<topic>". Throws std::invalid_argument when ns or topic is not valid.
std::string name(std::string_view ns, std::string_view topic);

/// Splits "rt/<ns>/<topic>" into ns (first segment) and topic (rest). Returns false (and leaves
/// the outputs alone) when `dds_topic` does not have that form.
bool split(std::string_view dds_topic, std::string& ns, std::string& topic);

}  // namespace orcamesh::mesh::topics
