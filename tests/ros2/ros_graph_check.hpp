#pragma once
// The ROS 2 graph as a ROS 2 tool builds it (rmw_dds_common's GraphCache): each participant's
// ros_discovery_info sample (rmw_dds_common/msg/ParticipantEntitiesInfo) names its nodes and the
// GIDs of their readers and writers. This checks it against what DDS discovery itself shows of
// the same participant: one node, /<ns>/<name> from the participant's name "<ns>/<name>", its
// writer GIDs exactly the participant's discovered publications and its reader GIDs exactly its
// discovered subscriptions (ros_discovery_info's own endpoints not counted, as rmw does), and
// USER_DATA "enclave=/;" (rmw_fastrtps ignores a participant without an enclave).

#include <map>
#include <set>
#include <string>
#include <vector>

namespace orcamesh::ros2_client {

/// What one participant announced on ros_discovery_info (the newest sample of its writer).
struct AnnouncedNode {
  std::string node_namespace, node_name;
  std::set<std::string> readers, writers;  ///< GIDs as 32 hex digits
};
struct Announced {
  std::string gid;                  ///< the participant's GID, 32 hex digits
  std::vector<AnnouncedNode> nodes;
  unsigned samples = 0;             ///< samples taken from this participant
};

/// What discovery shows of one participant.
struct Discovered {
  std::string name;       ///< entity name, "drone1/detector"
  std::string user_data;  ///< its USER_DATA as text
  std::set<std::string> readers, writers;  ///< endpoint GUIDs (ros_discovery_info's excluded)
};

/// Empty when `announced` (may be null: nothing announced) is right for `discovered`; else why not.
std::vector<std::string> graph_errors(const Discovered& discovered, const Announced* announced);

/// "/drone1/detector readers 5 writers 2" (or "(not announced)").
std::string describe(const Announced* announced);

}  // namespace orcamesh::ros2_client
