#pragma once
// The Cyclone DDS configuration a ROS 2 user gives rmw_cyclonedds_cpp (CYCLONEDDS_URI) to meet
// the orcamesh mesh on this machine: loopback only, no multicast, unicast peers.

#include <cstdint>
#include <string>
#include <vector>

namespace orcamesh::ros2_client {

/// DDS Security with Cyclone's built-in plugins (PKI-DH, Access-Permissions, AES-GCM-GMAC), as
/// rmw_cyclonedds_cpp configures it for a ROS 2 enclave: every file an absolute path, signed by
/// the deployment's CA (deploy/security/make-pki.sh makes them).
struct CycloneSecurity {
  std::string plugin_dir;            ///< holds libdds_security_{auth,ac,crypto}.so
  std::string identity_ca;           ///< the CA certificate that signed every identity
  std::string identity_certificate;  ///< this participant's certificate
  std::string private_key;           ///< its key
  std::string permissions_ca;        ///< the CA certificate that signed governance and permissions
  std::string governance;            ///< governance.p7s
  std::string permissions;           ///< this participant's permissions.p7s
};

/// The make-pki.sh layout: `dir`/ca/cert.pem, `dir`/governance.p7s, and the identity `name`'s
/// `dir`/identities/<name>/{cert.pem,key.pem,permissions.p7s}. Throws std::invalid_argument
/// naming a file that is missing.
CycloneSecurity security_from_pki(const std::string& plugin_dir, const std::string& dir, const std::string& name);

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
  /// DDS Security; plugin_dir empty = none (an unauthenticated participant).
  CycloneSecurity security;
};

/// The <CycloneDDS> XML for dds_create_domain (interface lo, AllowMulticast false, participant
/// index auto, the peers, the trace, the Security section). Throws std::invalid_argument on an
/// empty peer list, a peer with characters outside [0-9A-Za-z.:-] or a file name with XML markup
/// characters.
std::string cyclone_config_xml(const CycloneSetup& setup);

}  // namespace orcamesh::ros2_client
