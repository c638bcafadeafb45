#include "orcamesh/mesh/config.hpp"

#include <arpa/inet.h>
#include <fnmatch.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "orcamesh/mesh/topics.hpp"

#include "log.hpp"

namespace orcamesh::mesh {

const char* to_string(DiscoveryMode mode) {
  switch (mode) {
    case DiscoveryMode::localhost: return "localhost";
    case DiscoveryMode::peers: return "peers";
    case DiscoveryMode::server: return "server";
  }
  return "?";
}

const char* to_string(TransportMode mode) {
  switch (mode) {
    case TransportMode::shm_udp: return "shm_udp";
    case TransportMode::udp: return "udp";
  }
  return "?";
}

DiscoveryMode parse_discovery_mode(const std::string& text) {
  if (text == "localhost") return DiscoveryMode::localhost;
  if (text == "peers") return DiscoveryMode::peers;
  if (text == "server") return DiscoveryMode::server;
  throw std::invalid_argument("mesh.discovery: '" + text +
                              "' is not one of localhost, peers, server");
}

TransportMode parse_transport_mode(const std::string& text) {
  if (text == "shm_udp" || text == "shm+udp") return TransportMode::shm_udp;
  if (text == "udp") return TransportMode::udp;
  throw std::invalid_argument("mesh.transport: '" + text + "' is not one of shm_udp, udp");
}

namespace {

bool is_ipv4(const std::string& s) {
  in_addr a{};
  return ::inet_pton(AF_INET, s.c_str(), &a) == 1;
}

// "A.B.C.D" or "A.B.C.D:PORT" with PORT in [1, 65535].
bool is_ipv4_with_optional_port(const std::string& s, bool port_required) {
  const auto colon = s.find(':');
  if (colon == std::string::npos) return !port_required && is_ipv4(s);
  if (!is_ipv4(s.substr(0, colon))) return false;
  const std::string port = s.substr(colon + 1);
  if (port.empty() || port.size() > 5) return false;
  for (char c : port) {
    if (c < '0' || c > '9') return false;
  }
  const int p = std::stoi(port);
  return p >= 1 && p <= 65535;
}

[[noreturn]] void bad(const std::string& field, const std::string& why) {
  throw std::invalid_argument("mesh." + field + ": " + why);
}

std::vector<std::string> split_list(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, sep)) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

bool is_identity_name(const std::string& s) {
  // <namespace>.<participant>: [a-z][a-z0-9_]* '.' [a-z0-9_]+
  const auto dot = s.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == s.size()) return false;
  if (!topics::is_valid_namespace(s.substr(0, dot))) return false;
  for (char c : s.substr(dot + 1)) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

std::string file_uri(const std::filesystem::path& p) { return "file://" + std::filesystem::absolute(p).string(); }

}  // namespace

std::string SecurityConfig::identity_for(const std::string& ns, const std::string& name) const {
  return identity.empty() ? ns + "." + name : identity;
}

void SecurityConfig::check_files(const std::string& identity_name) const {
  if (!is_identity_name(identity_name)) {
    bad("security.identity", "'" + identity_name + "' is not <namespace>.<participant>");
  }
  const std::filesystem::path d(dir);
  const std::filesystem::path id = d / "identities" / identity_name;
  for (const auto& f : {d / "ca" / "cert.pem", d / "governance.p7s", id / "cert.pem", id / "key.pem",
                        id / "permissions.p7s"}) {
    // Who is refused, and the containers' remedy (their user is the image's, not the owner's).
    auto unreadable = [&f](const char* why) {
      bad("security.dir", "'" + f.string() + "' is not readable: " + why + " (uid " + std::to_string(::getuid()) +
                              ", gid " + std::to_string(::getgid()) + "; for containers: make-pki.sh --group 10001)");
    };
    std::error_code ec;
    const bool regular = std::filesystem::is_regular_file(f, ec);
    if (ec == std::errc::permission_denied) unreadable("a folder on its path denies this user");
    if (!regular) {
      bad("security.dir", "'" + f.string() + "' is missing (make it with deploy/security/make-pki.sh " + dir +
                              "; identity '" + identity_name + "')");
    }
    if (::access(f.c_str(), R_OK) != 0) unreadable("its mode denies this user");
  }
}

bool SecurityConfig::may_publish(const std::string& identity_name, const std::string& dds_topic) const {
  std::ifstream in(std::filesystem::path(dir) / "identities" / identity_name / "permissions.xml");
  if (!in) return true;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  // make-pki.sh writes one grant with at most one <publish> block of <topic> patterns.
  const auto begin = doc.find("<publish>");
  if (begin == std::string::npos) return false;
  const auto end = doc.find("</publish>", begin);
  std::size_t at = begin;
  while ((at = doc.find("<topic>", at)) != std::string::npos && at < end) {
    const auto close = doc.find("</topic>", at);
    if (close == std::string::npos) break;
    const std::string pattern = doc.substr(at + 7, close - at - 7);
    if (::fnmatch(pattern.c_str(), dds_topic.c_str(), 0) == 0) return true;
    at = close;
  }
  return false;
}

std::vector<std::pair<std::string, std::string>> SecurityConfig::properties(const std::string& identity_name) const {
  const std::filesystem::path d(dir);
  const std::filesystem::path id = d / "identities" / identity_name;
  const std::string ca = file_uri(d / "ca" / "cert.pem");
  // A separate permissions CA when the deployment has one; the identity CA otherwise.
  std::error_code ec;
  const std::string permissions_ca = std::filesystem::is_regular_file(d / "ca" / "permissions_ca.pem", ec)
                                         ? file_uri(d / "ca" / "permissions_ca.pem")
                                         : ca;
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", ca},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", file_uri(id / "cert.pem")},
      {"dds.sec.auth.builtin.PKI-DH.private_key", file_uri(id / "key.pem")},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", permissions_ca},
      {"dds.sec.access.builtin.Access-Permissions.governance", file_uri(d / "governance.p7s")},
      {"dds.sec.access.builtin.Access-Permissions.permissions", file_uri(id / "permissions.p7s")},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

void MeshConfig::validate() const {
  if (domain_id < 0 || domain_id > 232) bad("domain_id", "must be in [0, 232], got " + std::to_string(domain_id));
  if (!topics::is_valid_namespace(drone)) bad("drone", "'" + drone + "' is not a valid name ([a-z][a-z0-9_]*)");
  if (discovery == DiscoveryMode::peers && peers.empty()) bad("peers", "must list at least one peer in peers mode");
  for (const auto& p : peers) {
    if (!is_ipv4_with_optional_port(p, false)) bad("peers", "'" + p + "' is not A.B.C.D or A.B.C.D:PORT");
  }
  if (discovery == DiscoveryMode::server) {
    const auto servers = split_list(discovery_server, ';');
    if (servers.empty()) bad("discovery_server", "must name a server A.B.C.D:PORT in server mode");
    for (const auto& s : servers) {
      if (!is_ipv4_with_optional_port(s, true)) bad("discovery_server", "'" + s + "' is not A.B.C.D:PORT");
    }
  }
  for (const auto& i : interfaces) {
    if (!is_ipv4(i)) bad("interfaces", "'" + i + "' is not an IPv4 address");
  }
  if (socket_buffer_bytes < 65536u || socket_buffer_bytes > 268435456u) {
    bad("socket_buffer_bytes", "must be in [65536, 268435456], got " + std::to_string(socket_buffer_bytes));
  }
  if (shm_segment_bytes < (1u << 20) || shm_segment_bytes > (1u << 30)) {
    bad("shm_segment_bytes", "must be in [1048576, 1073741824], got " + std::to_string(shm_segment_bytes));
  }
  if (max_participants_per_host < 1 || max_participants_per_host > 120) {
    bad("max_participants_per_host", "must be in [1, 120], got " + std::to_string(max_participants_per_host));
  }
  if (!std::isfinite(stats_period_s) || stats_period_s < 0.0 || stats_period_s > 3600.0) {
    bad("stats_period_s", "must be in [0, 3600], got " + std::to_string(stats_period_s));
  }
  if (!security.identity.empty() && !is_identity_name(security.identity)) {
    bad("security.identity", "'" + security.identity + "' is not <namespace>.<participant>");
  }
  if (security.enabled() && discovery == DiscoveryMode::server) {
    // Fast DDS 2.9 derives an authenticated participant's GUID from its certificate, so a
    // secured server is not at the well-known prefix its clients look for (secure discovery
    // servers came with Fast DDS 2.10).
    bad("discovery", "server mode cannot be combined with DDS Security on Fast DDS 2.9; use peers (unicast initial "
                     "peers, no multicast) or localhost");
  }
  if (security.enabled() && !std::filesystem::is_directory(security.dir)) {
    bad("security.dir", "'" + security.dir + "' is not a directory (make it with deploy/security/make-pki.sh)");
  }
}

MeshConfig mesh_config_from_yaml(const config::Node& n) {
  MeshConfig c;
  auto wrap = [&](const char* key, auto&& fn) {
    try {
      fn();
    } catch (const std::invalid_argument& e) {
      n.fail(key, e.what());
    }
  };
  c.domain_id = static_cast<int>(n.integer_in("domain_id", c.domain_id, 0, 232));
  c.drone = n.get_or<std::string>("drone", c.drone);
  if (!topics::is_valid_namespace(c.drone)) n.fail("drone", "'" + c.drone + "' is not a valid name ([a-z][a-z0-9_]*)");
  if (n.has("discovery")) {
    const auto text = n.get<std::string>("discovery");
    wrap("discovery", [&] { c.discovery = parse_discovery_mode(text); });
  }
  c.peers = n.get_or<std::vector<std::string>>("peers", c.peers);
  c.discovery_server = n.get_or<std::string>("discovery_server", c.discovery_server);
  c.discovery_super_client = n.get_or<bool>("discovery_super_client", c.discovery_super_client);
  if (n.has("transport")) {
    const auto text = n.get<std::string>("transport");
    wrap("transport", [&] { c.transport = parse_transport_mode(text); });
  }
  c.interfaces = n.get_or<std::vector<std::string>>("interfaces", c.interfaces);
  c.qos_file = n.get_or<std::string>("qos_file", c.qos_file);
  if (!c.qos_file.empty() && std::filesystem::path(c.qos_file).is_relative() && !n.source().empty() &&
      n.source().front() != '<') {
    c.qos_file = (std::filesystem::path(n.source()).parent_path() / c.qos_file).string();
  }
  c.socket_buffer_bytes = static_cast<std::uint32_t>(
      n.integer_in("socket_buffer_bytes", c.socket_buffer_bytes, 65536, 268435456));
  c.shm_segment_bytes = static_cast<std::uint32_t>(
      n.integer_in("shm_segment_bytes", c.shm_segment_bytes, 1048576, 1073741824));
  c.max_participants_per_host = static_cast<std::uint32_t>(
      n.integer_in("max_participants_per_host", c.max_participants_per_host, 1, 120));
  c.stats_period_s = n.number_in("stats_period_s", c.stats_period_s, 0, 3600);
  if (auto sec = n.optional_child("security")) {
    c.security.dir = sec->get_or<std::string>("dir", "");
    if (!c.security.dir.empty() && std::filesystem::path(c.security.dir).is_relative() && !n.source().empty() &&
        n.source().front() != '<') {
      c.security.dir = (std::filesystem::path(n.source()).parent_path() / c.security.dir).string();
    }
    c.security.identity = sec->get_or<std::string>("identity", "");
    sec->reject_unknown_keys();
  }
  // Read by MeshOptions::resolve (a library default has no place for it).
  (void)n.get_or<bool>("insecure", false);
  // Cross-field checks (e.g. peers required in peers mode), reported against the section.
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    std::string msg = e.what();
    std::string field = msg.substr(5, msg.find(':') - 5);  // "mesh.<field>: ..."
    n.fail(field, msg.substr(msg.find(':') + 2));
  }
  n.reject_unknown_keys();
  return c;
}

void MeshOptions::add_to(CLI::App& app) {
  app.add_option("--config", config_path_, "YAML file with a `mesh:` section (and the service's own)")
      ->check(CLI::ExistingFile);
  app.add_option_function<int>("--domain", [this](const int& d) { domain_ = d; }, "DDS domain id [0, 232]");
  app.add_option("--drone", drone_, "namespace of this process: drone1, drone2, ... or world");
  app.add_option("--discovery", discovery_, "localhost (default: loopback only) | peers | server")
      ->check(CLI::IsMember({"localhost", "peers", "server"}));
  app.add_option("--peers", peers_, "peers mode: A.B.C.D[:PORT] of every host (comma separated)")
      ->delimiter(',');
  app.add_option("--discovery-server", server_, "server mode: A.B.C.D:PORT[;A.B.C.D:PORT] (ids 0, 1, ...)");
  app.add_flag("--super-client", super_client_,
               "server mode: discovery-server SUPER_CLIENT (learns every endpoint the server knows, not only "
               "those matching its own)");
  app.add_option("--transport", transport_, "shm_udp (one host, default) | udp (across hosts)")
      ->check(CLI::IsMember({"shm_udp", "shm+udp", "udp"}));
  app.add_option("--qos-file", qos_file_, "QoS XML profiles (default: deploy/qos/orcamesh_qos.xml found from the executable)");
  app.add_option("--security", security_dir_,
                 "DDS Security material made by deploy/security/make-pki.sh (authentication, access control, "
                 "encryption); required unless --insecure")
      ->envname("ORCAMESH_SECURITY_DIR");
  app.add_option("--identity", identity_, "identity in the security directory (default <namespace>.<participant>)");
  app.add_flag("--insecure", insecure_,
               "DEVELOPMENT ONLY: run without DDS Security (any participant that reaches this one can read and "
               "command it)")
      ->envname("ORCAMESH_INSECURE");
}

MeshConfig MeshOptions::resolve() {
  MeshConfig c;
  if (!config_path_.empty()) {
    file_ = config::Node::load_file(config_path_);
    if (auto section = file_->optional_child("mesh")) {
      c = mesh_config_from_yaml(*section);
    }
  }
  if (domain_) c.domain_id = *domain_;
  if (!drone_.empty()) c.drone = drone_;
  if (!discovery_.empty()) c.discovery = parse_discovery_mode(discovery_);
  if (!peers_.empty()) c.peers = peers_;
  if (!server_.empty()) c.discovery_server = server_;
  if (super_client_) c.discovery_super_client = true;
  if (!transport_.empty()) c.transport = parse_transport_mode(transport_);
  if (!qos_file_.empty()) c.qos_file = qos_file_;
  bool file_insecure = false;
  if (file_) {
    if (auto section = file_->optional_child("mesh")) file_insecure = section->get_or<bool>("insecure", false);
  }
  if (!security_dir_.empty()) c.security.dir = security_dir_;
  if (!identity_.empty()) c.security.identity = identity_;
  // Precedence: --insecure ($ORCAMESH_INSECURE), then --security ($ORCAMESH_SECURITY_DIR), then
  // the file's mesh.insecure, then its mesh.security.dir.
  const bool insecure = insecure_ || (security_dir_.empty() && file_insecure);
  if (insecure) c.security.dir.clear();
  if (!insecure && !c.security.enabled()) {
    bad("security",
        "DDS Security is on by default: give --security DIR (or $ORCAMESH_SECURITY_DIR; make DIR with "
        "deploy/security/make-pki.sh DIR --drones ...), or --insecure for development only");
  }
  insecure_resolved_ = insecure;
  if (insecure) {
    detail::log().warn(
        "INSECURE: DDS Security is off (--insecure, for development only): any participant that can reach this "
        "process can read its topics and command it");
  }
  c.validate();
  return c;
}

}  // namespace orcamesh::mesh
