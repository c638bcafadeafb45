#pragma once
// Mesh configuration: which DDS domain, which drone namespace, how discovery finds peers and
// which transports carry data. Read from YAML (a `mesh:` section) and overridden from the
// command line with the standard options added by MeshOptions.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "orcamesh/config/config.hpp"

namespace CLI {
class App;
}

namespace orcamesh::mesh {

/// How a participant finds the others.
enum class DiscoveryMode {
  /// DEFAULT. Nothing leaves loopback: builtin transports off, UDPv4 restricted to 127.0.0.1
  /// (plus shared memory), metatraffic unicast on 127.0.0.1, initial peers 127.0.0.1 on the
  /// well-known ports of participant ids 0..max_participants_per_host-1, no multicast at all.
  localhost,
  /// Unicast initial peers (`peers`), no multicast: hosts, containers, network namespaces.
  peers,
  /// Client of a Fast DDS discovery server (`fastdds discovery -i 0 -l ADDR -p PORT`).
  server,
};

/// Which transports carry data.
enum class TransportMode {
  shm_udp,  ///< shared memory + UDPv4: processes on one host (SHM carries data between them)
  udp,      ///< UDPv4 only: across hosts / network namespaces (SHM does not match there)
};

const char* to_string(DiscoveryMode mode);
const char* to_string(TransportMode mode);
/// Parses "localhost" | "peers" | "server"; throws std::invalid_argument otherwise.
DiscoveryMode parse_discovery_mode(const std::string& text);
/// Parses "shm_udp" (alias "shm+udp") | "udp"; throws std::invalid_argument otherwise.
TransportMode parse_transport_mode(const std::string& text);

/// DDS Security (Fast DDS's built-in PKI-DH authentication, Access-Permissions and
/// AES-GCM-GMAC) from a directory made by deploy/security/make-pki.sh:
///   <dir>/ca/cert.pem                         identity CA (and permissions CA, unless
///   <dir>/ca/permissions_ca.pem               a separate permissions CA is there)
///   <dir>/governance.p7s                      signed domain rules
///   <dir>/identities/<identity>/{cert.pem, key.pem, permissions.p7s}
/// Every executable requires it unless started with --insecure (MeshOptions); the library
/// default (empty dir) is off, for in-process tests that make their own participants.
struct SecurityConfig {
  /// Directory of the security material; "" = off.
  std::string dir;
  /// Identity in <dir>/identities; "" = derived from the participant: "<namespace>.<name>"
  /// (drone1/detector -> drone1.detector).
  std::string identity;
  bool enabled() const { return !dir.empty(); }
  /// The identity a participant named `ns`/`name` uses.
  std::string identity_for(const std::string& ns, const std::string& name) const;
  /// Throws std::invalid_argument naming the field ("mesh.security.dir: ...") when a file of
  /// the identity is missing or unreadable, so that a bad setup fails at start-up by name
  /// rather than as a refused participant.
  void check_files(const std::string& identity_name) const;
  /// Whether the identity's permissions (the permissions.xml make-pki.sh signed, beside the
  /// .p7s) list a publish pattern matching `dds_topic`. Only to skip an endpoint DDS would
  /// refuse anyway (Fast DDS enforces the signed document); true when the file is unreadable.
  bool may_publish(const std::string& identity_name, const std::string& dds_topic) const;
  /// The Fast DDS properties (dds.sec.*) of that identity, as file:// URIs.
  std::vector<std::pair<std::string, std::string>> properties(const std::string& identity_name) const;
};

/// Everything a Participant needs. Defaults are the safe single-host setup.
struct MeshConfig {
  /// DDS domain id, [0, 232].
  int domain_id = 0;
  /// Namespace of this process: a drone name ("drone1", ...) or "world". Pattern
  /// [a-z][a-z0-9_]*. Topics of this process are rt/<drone>/<topic>.
  std::string drone = "drone1";
  DiscoveryMode discovery = DiscoveryMode::localhost;
  /// peers mode: remote participants as IPv4 "A.B.C.D" (well-known ports of participant ids
  /// 0..max_participants_per_host-1) or "A.B.C.D:PORT" (one metatraffic unicast port).
  /// Must be non-empty in peers mode. Ignored otherwise.
  std::vector<std::string> peers;
  /// server mode: "A.B.C.D:PORT" of the discovery server with id 0; several servers are
  /// separated by ';' and get ids 0, 1, ... (as ROS_DISCOVERY_SERVER). Ignored otherwise.
  std::string discovery_server = "127.0.0.1:11811";
  /// server mode: be a discovery-server SUPER_CLIENT instead of a plain CLIENT. A plain client
  /// is only told about the endpoints that match its own (so a process without readers and
  /// writers learns almost nothing); a super client receives every participant and endpoint the
  /// server knows, like a participant in simple discovery. For tools that must see the whole
  /// graph (orcamesh_monitor sets it itself in server mode). Costs one copy of all discovery
  /// traffic. Ignored in the other modes (they already see everything they can reach).
  bool discovery_super_client = false;
  TransportMode transport = TransportMode::shm_udp;
  /// peers/server modes: IPv4 addresses of the local interfaces UDP may use (empty = all of
  /// this host / namespace). localhost mode always uses exactly 127.0.0.1.
  std::vector<std::string> interfaces;
  /// XML QoS profiles file; "" = default search (see qos.hpp / find_qos_file()).
  std::string qos_file;
  /// UDP socket send and receive buffer size, bytes, [65536, 268435456]. 4 MiB carries
  /// 640x360 mono images at 30 Hz over UDP without loss.
  std::uint32_t socket_buffer_bytes = 4u * 1024u * 1024u;
  /// Shared-memory segment size per participant, bytes, [1 MiB, 1 GiB]. 8 MiB holds >30
  /// 640x360 mono images (230 KB each).
  std::uint32_t shm_segment_bytes = 8u * 1024u * 1024u;
  /// localhost/peers modes: how many participants per host discovery reaches when a peer is
  /// given without port, [1, 120].
  std::uint32_t max_participants_per_host = 32;
  /// Period of the rt/<drone>/mesh/stats report, s; 0 disables it. [0, 3600].
  double stats_period_s = 1.0;
  /// DDS Security; off in the library default, required by MeshOptions (see there).
  SecurityConfig security;

  /// Throws std::invalid_argument naming the first bad field ("mesh.peers: ...").
  void validate() const;
};

/// Reads a `mesh:` section (the node itself, not its parent). Every key is optional and
/// defaults to MeshConfig{}; keys: domain_id, drone, discovery, peers (list), discovery_server,
/// discovery_super_client (bool), transport, interfaces (list), qos_file, socket_buffer_bytes, shm_segment_bytes,
/// max_participants_per_host, stats_period_s, security ({dir, identity}; a relative dir is
/// resolved against the YAML file's folder), insecure (bool). Throws config::ConfigError naming the key for a
/// bad value and for an unknown key inside the section. Relative qos_file paths are resolved
/// against the YAML file's folder.
MeshConfig mesh_config_from_yaml(const config::Node& mesh_section);

/// The standard command-line options of every mesh executable.
///
///   orcamesh::mesh::MeshOptions mesh_options;
///   CLI::App app{"detector"};
///   mesh_options.add_to(app);
///   CLI11_PARSE(app, argc, argv);
///   orcamesh::mesh::MeshConfig cfg = mesh_options.resolve();
///
/// Options: --config FILE (YAML with an optional `mesh:` section), --domain N, --drone NAME,
/// --discovery localhost|peers|server, --peers ADDR[,ADDR...], --discovery-server ADDR:PORT,
/// --super-client (server mode: discovery_super_client = true), --transport shm_udp|udp, --qos-file FILE,
/// --security DIR (default: $ORCAMESH_SECURITY_DIR), --identity NAME, --insecure.
/// Command-line values override the file.
///
/// Security is on by default: resolve() throws unless a security directory is given (option,
/// environment or the file's mesh.security.dir) or --insecure (mesh.insecure: true) is, and
/// `insecure()` then tells the service to say so when it starts.
class MeshOptions {
 public:
  /// Adds the options to `app`. `app` must outlive this object's use of resolve().
  void add_to(CLI::App& app);
  /// After parsing: the file's `mesh:` section (if --config was given) with command-line
  /// overrides applied, validated. Throws config::ConfigError (file) or std::invalid_argument.
  MeshConfig resolve();
  /// The whole --config file (if given), for a service's own sections; resolve() must have
  /// been called. The `mesh:` keys are already marked read, so the service can call
  /// reject_unknown_keys() on the root after reading its own sections.
  const std::optional<config::Node>& config_file() const { return file_; }
  /// After resolve(): true when the process runs without DDS Security (--insecure).
  bool insecure() const { return insecure_resolved_; }

 private:
  std::string config_path_;
  std::optional<int> domain_;
  std::string drone_;
  std::string discovery_;
  std::vector<std::string> peers_;
  std::string server_;
  bool super_client_ = false;
  std::string transport_;
  std::string qos_file_;
  std::string security_dir_;
  std::string identity_;
  bool insecure_ = false;
  bool insecure_resolved_ = false;
  std::optional<config::Node> file_;
};

}  // namespace orcamesh::mesh
