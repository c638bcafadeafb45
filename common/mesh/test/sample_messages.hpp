#pragma once
// Valid and malformed samples of every message type, for the mesh tests and the test peer.
// A sample's sequence number is carried in header.stamp.sec (>= 1), so a reader can tell
// which sample it got.

#include <cstdint>
#include <string>
#include <vector>

#include "orcamesh/mesh/messages.hpp"

namespace orcamesh::mesh::testing {

sensor_msgs::msg::Image image(const std::string& drone, std::int32_t seq, std::uint32_t width = 64,
                              std::uint32_t height = 36);
sensor_msgs::msg::CameraInfo camera_info(const std::string& drone, std::int32_t seq);
nav_msgs::msg::Odometry odometry(const std::string& drone, std::int32_t seq);
orcamesh_msgs::msg::Detections detections(const std::string& drone, std::int32_t seq, int n_tags);
orcamesh_msgs::msg::RelativeStates relative_states(const std::string& drone, std::int32_t seq);
geometry_msgs::msg::TwistStamped twist(std::int32_t seq);
orcamesh_msgs::msg::AvoidanceStatus avoidance_status(const std::string& drone, std::int32_t seq);
orcamesh_msgs::msg::MocapFrame mocap(std::int32_t seq);

/// The topic kinds the test peer exchanges, one per message type of idl/.
const std::vector<std::string>& exchanged_topics();

}  // namespace orcamesh::mesh::testing
