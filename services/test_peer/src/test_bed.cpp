#include "orcamesh/test_peer/test_bed.hpp"

#include <utility>

namespace orcamesh::test_peer {

TestBed::TestBed(std::vector<std::string> argv, const std::string& qos_file, const std::string& peer_name) {
  argv.insert(argv.end(), {"--domain", std::to_string(domain_.id()), "--qos-file", qos_file});
  service_.emplace(std::move(argv));
  mesh::MeshConfig cfg;
  cfg.domain_id = domain_.id();
  cfg.drone = "drone1";
  cfg.qos_file = qos_file;
  cfg.stats_period_s = 0.0;
  peer_.emplace(cfg, peer_name);
}

}  // namespace orcamesh::test_peer
