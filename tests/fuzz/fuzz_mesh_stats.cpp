// rt/<drone>/mesh/stats (orcamesh_msgs/MeshStats) as the monitor reads it: the validator only
// (the monitor shows the fields as they are).
#include "orcamesh/mesh/messages.hpp"
#include "wire_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)orcamesh::fuzz::receive_valid<orcamesh_msgs::msg::MeshStatsPubSubType>(data, size);
  return 0;
}
