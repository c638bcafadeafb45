#pragma once
// Payload checks of each ROS 2 message type the mesh publishes, on the C types idlc generated
// from this folder's IDL. Each returns "" for a right sample, else the first reason it is not
// (the values a ROS 2 user relies on: sizes, encodings, frames, finite numbers, unit
// quaternions, speeds within the vehicle's limit, the namespace's own drone).

#include <string>

#include "geometry_msgs/msg/dds_/TwistStamped_.h"
#include "nav_msgs/msg/dds_/Odometry_.h"
#include "orcamesh_msgs/msg/dds_/AvoidanceStatus_.h"
#include "orcamesh_msgs/msg/dds_/Detections_.h"
#include "orcamesh_msgs/msg/dds_/MeshStats_.h"
#include "orcamesh_msgs/msg/dds_/MocapFrame_.h"
#include "orcamesh_msgs/msg/dds_/RelativeStates_.h"
#include "sensor_msgs/msg/dds_/CameraInfo_.h"
#include "sensor_msgs/msg/dds_/Image_.h"
#include "topic_table.hpp"

namespace orcamesh::ros2_client {

std::string check_image(const sensor_msgs_msg_dds__Image_& m, const std::string& ns, const Expect& e);
std::string check_camera_info(const sensor_msgs_msg_dds__CameraInfo_& m, const std::string& ns, const Expect& e);
std::string check_odometry(const nav_msgs_msg_dds__Odometry_& m, const std::string& ns, const Expect& e);
/// preferred_velocity and cmd_velocity: world frame, finite, within the vehicle's speed.
std::string check_velocity(const geometry_msgs_msg_dds__TwistStamped_& m, const std::string& ns, const Expect& e);
std::string check_detections(const orcamesh_msgs_msg_dds__Detections_& m, const std::string& ns, const Expect& e);
std::string check_relative_states(const orcamesh_msgs_msg_dds__RelativeStates_& m, const std::string& ns,
                                  const Expect& e);
std::string check_avoidance_status(const orcamesh_msgs_msg_dds__AvoidanceStatus_& m, const std::string& ns,
                                   const Expect& e);
std::string check_mocap(const orcamesh_msgs_msg_dds__MocapFrame_& m, const std::string& ns, const Expect& e);
std::string check_mesh_stats(const orcamesh_msgs_msg_dds__MeshStats_& m, const std::string& ns, const Expect& e);

}  // namespace orcamesh::ros2_client
