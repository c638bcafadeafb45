#include "orcamesh/mesh/reception.hpp"

namespace orcamesh::mesh {

std::uint64_t rejected_samples(const std::vector<EndpointStats>& endpoints) {
  std::uint64_t n = 0;
  for (const EndpointStats& e : endpoints) {
    if (!e.is_writer) n += e.rejected;
  }
  return n;
}

}  // namespace orcamesh::mesh
