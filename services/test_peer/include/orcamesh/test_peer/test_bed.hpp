#pragma once
// The setting of every service's DDS test: the service under test as a child process on a DDS
// domain of this test, and the test's own participant (in drone1's namespace) on that domain.
// Both run without DDS Security, as the tests' ORCAMESH_INSECURE=1 says (security is what the
// security tests and every flight check).

#include <optional>
#include <string>
#include <vector>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/testing/dds_domain.hpp"
#include "orcamesh/test_peer/service_process.hpp"

namespace orcamesh::test_peer {

class TestBed {
 public:
  /// Starts argv (the service and its own options; --domain and --qos-file are added), then
  /// creates the peer participant named peer_name. Throws what ServiceProcess, DomainLock and
  /// mesh::Participant throw.
  TestBed(std::vector<std::string> argv, const std::string& qos_file, const std::string& peer_name);
  ServiceProcess& service() { return *service_; }
  mesh::Participant& peer() { return *peer_; }

 private:
  testing::DomainLock domain_;
  std::optional<ServiceProcess> service_;
  std::optional<mesh::Participant> peer_;
};

}  // namespace orcamesh::test_peer
