#pragma once
// The Cyclone DDS configuration a ROS 2 user gives rmw_cyclonedds_cpp (CYCLONEDDS_URI) to meet
// the orcamesh mesh on this machine: loopback only, no multicast, unicast peers.

#include <cstdint>
#include <string>
#include <vector>

namespace orcamesh::ros2_client {

struct CycloneSetup {
  /// Unicast discovery peers, "ADDR" (Cyclone tries the well-known ports of participant indices
  /// 0..max_participant_index) or "ADDR:PORT" (that one port, e.g. a discovery server's).
  std::vector<std::string> peers{"127.0.0.1"};
  /// Highest participant index probed at a peer without a port; the mesh's localhost mode uses
  /// ids 0..31 (MeshConfig::max_participants_per_host).
  std::uint32_t max_participant_index = 31;
  /// Receive buffer, bytes: 640x360 images over UDP need more than the default.
  std::uint32_t socket_receive_buffer_bytes = 4u * 1024u * 1024u;
  /// When not empty: Cyclone's own trace (verbosity finest) goes to this file.
  std::string trace_file;
};

/// The <CycloneDDS> XML for dds_create_domain (interface lo, AllowMulticast false, participant
/// index auto, the peers, the trace). Throws std::invalid_argument on an empty peer list, a peer
/// with characters outside [0-9A-Za-z.:-] or a trace file name with XML markup characters.
std::string cyclone_config_xml(const CycloneSetup& setup);

}  // namespace orcamesh::ros2_client
