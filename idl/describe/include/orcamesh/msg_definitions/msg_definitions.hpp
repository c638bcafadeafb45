#pragma once
// Every message type of idl/ as a ROS 2 tool describes it (target orcamesh::msg_definitions,
// DDS-free), generated at build time from the IDL files themselves (orcamesh_msg_describe;
// idl/describe/src/describe.hpp has the rules): its complete message definition in rosbag2's
// `ros2idl` encoding, which Foxglove and rosbag2 (Iron and later) decode a bag's messages
// with, and its REP 2011 type hash (RIHS01), as `ros2 bag` and rmw write it.

#include <string>
#include <string_view>
#include <vector>

namespace orcamesh::msg_definitions {

struct Definition {
  std::string type;       ///< ROS 2 name, "geometry_msgs/msg/TwistStamped"
  std::string encoding;   ///< "ros2idl"
  std::string text;       ///< the type's IDL file then each of its dependencies', rosbag2's delimiters between
  std::string type_hash;  ///< "RIHS01_" + 64 hex digits
};

/// Every type of idl/, sorted by name.
const std::vector<Definition>& all();
/// The type named `ros2_type`, or nullptr for a type not in idl/.
const Definition* find(std::string_view ros2_type);

}  // namespace orcamesh::msg_definitions
