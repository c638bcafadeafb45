#pragma once
// The ROS 2 graph of an orcamesh participant: the rmw_dds_common/msg/ParticipantEntitiesInfo
// sample every ROS 2 participant publishes on the DDS topic `ros_discovery_info`, so that ROS 2
// tools (`ros2 node list`, `ros2 node info`, rqt_graph) name the mesh's processes as nodes.
//
// Facts from ROS 2 (rmw_dds_common's messages, rmw_fastrtps' context setup):
//   - topic "ros_discovery_info", with no "rt/" prefix (avoid_ros_namespace_conventions);
//   - type rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_ (idl/rmw_dds_common/msg/);
//   - writer QoS reliable, transient local, keep last 1, no deadline, no lease (QosKind::status);
//   - a GID is the 16-byte DDS GUID (12-byte prefix, then the 4-byte entity id), the form of
//     ROS 2 Iron and later (Humble used 24 bytes, the GUID followed by zeros);
//   - rmw_fastrtps takes a participant into its graph only when its USER_DATA holds
//     "enclave=<enclave>;" (kUserData: orcamesh participants are in the root enclave "/").
// One participant is one node: "drone1/detector" is node "detector" in namespace "/drone1".
// Its readers and writers are every endpoint the participant made (mesh/stats included),
// never the ros_discovery_info writer itself (rmw lists node entities only).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h"

namespace orcamesh::mesh::ros_graph {

inline constexpr std::string_view kTopic = "ros_discovery_info";
inline constexpr std::string_view kUserData = "enclave=/;";

using Guid = std::array<std::uint8_t, 16>;

struct NodeName {
  std::string node_namespace;  ///< "/drone1"
  std::string node_name;       ///< "detector"
};

/// "<ns>/<name>" -> {"/<ns>", "<name>"}; a name without '/' is in the root namespace "/".
/// Throws std::invalid_argument for an empty name or part.
NodeName node_of(const std::string& participant_name);

/// The sample: participant GID and one node with these readers and writers (in this order).
rmw_dds_common::msg::ParticipantEntitiesInfo entities_info(const Guid& participant, const NodeName& node,
                                                           const std::vector<Guid>& readers,
                                                           const std::vector<Guid>& writers);

}  // namespace orcamesh::mesh::ros_graph
