#include "cyclone_config.hpp"

#include <filesystem>
#include <stdexcept>

namespace fs = std::filesystem;

namespace orcamesh::ros2_client {

namespace {

std::string xml_safe(const std::string& what, const std::string& v) {
  if (v.find_first_of("<>&\"'") != std::string::npos) {
    throw std::invalid_argument("cyclone config: " + what + " '" + v + "' has XML markup");
  }
  return v;
}

std::string uri(const std::string& what, const std::string& path) { return "file:" + xml_safe(what, path); }

std::string library(const CycloneSecurity& s, const char* name, const char* init, const char* finalize) {
  return "<Library path=\"" + xml_safe("plugin dir", s.plugin_dir) + "/lib" + name + ".so\" initFunction=\"" + init +
         "\" finalizeFunction=\"" + finalize + "\"/>";
}

// Cyclone's <Security> element (its configuration reference, Domain/Security).
std::string security_xml(const CycloneSecurity& s) {
  if (s.plugin_dir.empty()) return "";
  return "<Security><Authentication>" + library(s, "dds_security_auth", "init_authentication", "finalize_authentication") +
         "<IdentityCertificate>" + uri("identity certificate", s.identity_certificate) + "</IdentityCertificate>"
         "<IdentityCA>" + uri("identity CA", s.identity_ca) + "</IdentityCA>"
         "<PrivateKey>" + uri("private key", s.private_key) + "</PrivateKey></Authentication>"
         "<AccessControl>" + library(s, "dds_security_ac", "init_access_control", "finalize_access_control") +
         "<PermissionsCA>" + uri("permissions CA", s.permissions_ca) + "</PermissionsCA>"
         "<Governance>" + uri("governance", s.governance) + "</Governance>"
         "<Permissions>" + uri("permissions", s.permissions) + "</Permissions></AccessControl>"
         "<Cryptographic>" + library(s, "dds_security_crypto", "init_crypto", "finalize_crypto") +
         "</Cryptographic></Security>";
}

}  // namespace

CycloneSecurity security_from_pki(const std::string& plugin_dir, const std::string& dir, const std::string& name) {
  const fs::path d = fs::absolute(dir);
  const fs::path id = d / "identities" / name;
  CycloneSecurity s;
  s.plugin_dir = plugin_dir;
  s.identity_ca = (d / "ca" / "cert.pem").string();
  s.permissions_ca = s.identity_ca;
  s.identity_certificate = (id / "cert.pem").string();
  s.private_key = (id / "key.pem").string();
  s.governance = (d / "governance.p7s").string();
  s.permissions = (id / "permissions.p7s").string();
  for (const std::string& f : {s.identity_ca, s.identity_certificate, s.private_key, s.governance, s.permissions,
                               plugin_dir + "/libdds_security_auth.so"}) {
    if (!fs::exists(f)) throw std::invalid_argument("cyclone security: " + f + " is missing");
  }
  return s;
}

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
    trace = "<Tracing><Verbosity>finest</Verbosity><OutputFile>" + xml_safe("trace file name", setup.trace_file) +
            "</OutputFile></Tracing>";
  }
  return "<CycloneDDS><Domain Id=\"any\">"
         "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
         "<MaxAutoParticipantIndex>" + std::to_string(setup.max_participant_index) + "</MaxAutoParticipantIndex>"
         "<Peers>" + peers + "</Peers></Discovery>"
         "<Internal><SocketReceiveBufferSize min=\"" + std::to_string(setup.socket_receive_buffer_bytes) +
         "B\"/></Internal>" +
         trace + security_xml(setup.security) + "</Domain></CycloneDDS>";
}

}  // namespace orcamesh::ros2_client
