#include "orcamesh/mesh/ros_graph.hpp"

#include <stdexcept>

namespace orcamesh::mesh::ros_graph {

NodeName node_of(const std::string& participant_name) {
  const auto slash = participant_name.rfind('/');
  NodeName n;
  n.node_namespace = slash == std::string::npos ? "/" : "/" + participant_name.substr(0, slash);
  n.node_name = slash == std::string::npos ? participant_name : participant_name.substr(slash + 1);
  if (n.node_name.empty() || n.node_namespace == "//" || (slash == 0)) {
    throw std::invalid_argument("participant name '" + participant_name + "' is no ROS 2 node name ('<ns>/<name>')");
  }
  return n;
}

namespace {
std::vector<rmw_dds_common::msg::Gid> gids(const std::vector<Guid>& guids) {
  std::vector<rmw_dds_common::msg::Gid> out(guids.size());
  for (std::size_t i = 0; i < guids.size(); ++i) out[i].data(guids[i]);
  return out;
}
}  // namespace

rmw_dds_common::msg::ParticipantEntitiesInfo entities_info(const Guid& participant, const NodeName& node,
                                                           const std::vector<Guid>& readers,
                                                           const std::vector<Guid>& writers) {
  rmw_dds_common::msg::NodeEntitiesInfo n;
  n.node_namespace(node.node_namespace);
  n.node_name(node.node_name);
  n.reader_gid_seq(gids(readers));
  n.writer_gid_seq(gids(writers));
  rmw_dds_common::msg::ParticipantEntitiesInfo info;
  info.gid().data(participant);
  info.node_entities_info_seq({std::move(n)});
  return info;
}

}  // namespace orcamesh::mesh::ros_graph
