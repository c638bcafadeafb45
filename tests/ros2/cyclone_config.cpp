#include "cyclone_config.hpp"

#include <stdexcept>

namespace orcamesh::ros2_client {

std::string cyclone_config_xml(const CycloneSetup& setup) {
  if (setup.peers.empty()) throw std::invalid_argument("cyclone config: no discovery peer");
  std::string peers;
  for (const auto& p : setup.peers) {
    if (p.empty() || p.find_first_not_of("0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ.:-") !=
                         std::string::npos) {
      throw std::invalid_argument("cyclone config: peer '" + p + "' is not an address[:port]");
    }
    peers += "<Peer address=\"" + p + "\"/>";
  }
  std::string trace;
  if (!setup.trace_file.empty()) {
    if (setup.trace_file.find_first_of("<>&\"'") != std::string::npos) {
      throw std::invalid_argument("cyclone config: trace file name '" + setup.trace_file + "' has XML markup");
    }
    trace = "<Tracing><Verbosity>finest</Verbosity><OutputFile>" + setup.trace_file + "</OutputFile></Tracing>";
  }
  return "<CycloneDDS><Domain Id=\"any\">"
         "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
         "<MaxAutoParticipantIndex>" + std::to_string(setup.max_participant_index) + "</MaxAutoParticipantIndex>"
         "<Peers>" + peers + "</Peers></Discovery>"
         "<Internal><SocketReceiveBufferSize min=\"" + std::to_string(setup.socket_receive_buffer_bytes) +
         "B\"/></Internal>" +
         trace + "</Domain></CycloneDDS>";
}

}  // namespace orcamesh::ros2_client
