#include "ros_graph_check.hpp"

namespace orcamesh::ros2_client {

namespace {
std::string node_path(const AnnouncedNode& n) {
  return n.node_namespace == "/" ? "/" + n.node_name : n.node_namespace + "/" + n.node_name;
}
std::string missing(const std::set<std::string>& want, const std::set<std::string>& have) {
  std::string out;
  for (const auto& g : want) {
    if (!have.count(g)) out += " " + g;
  }
  return out;
}
}  // namespace

std::vector<std::string> graph_errors(const Discovered& d, const Announced* a) {
  std::vector<std::string> errors;
  if (d.user_data.find("enclave=/;") == std::string::npos) {
    errors.push_back(d.name + ": USER_DATA '" + d.user_data + "' has no enclave=/; (ROS 2 tools skip it)");
  }
  if (a == nullptr) {
    errors.push_back(d.name + ": no ros_discovery_info sample");
    return errors;
  }
  if (a->nodes.size() != 1) {
    errors.push_back(d.name + ": " + std::to_string(a->nodes.size()) + " nodes announced, expected 1");
    return errors;
  }
  const AnnouncedNode& n = a->nodes.front();
  const std::string want = "/" + d.name;
  if (node_path(n) != want) errors.push_back(d.name + ": announced as node " + node_path(n) + ", expected " + want);
  if (n.writers != d.writers) {
    errors.push_back(d.name + ": writer GIDs differ: announced, not discovered:" + missing(n.writers, d.writers) +
                     "; discovered, not announced:" + missing(d.writers, n.writers));
  }
  if (n.readers != d.readers) {
    errors.push_back(d.name + ": reader GIDs differ: announced, not discovered:" + missing(n.readers, d.readers) +
                     "; discovered, not announced:" + missing(d.readers, n.readers));
  }
  return errors;
}

std::string describe(const Announced* a) {
  if (a == nullptr) return "(not announced)";
  std::string out;
  for (const auto& n : a->nodes) {
    out += node_path(n) + " readers " + std::to_string(n.readers.size()) + " writers " + std::to_string(n.writers.size());
  }
  return out + " (" + std::to_string(a->samples) + " samples)";
}

}  // namespace orcamesh::ros2_client
