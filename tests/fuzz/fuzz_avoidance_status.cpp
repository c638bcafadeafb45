// rt/<drone>/avoidance_status (orcamesh_msgs/AvoidanceStatus) as the observers read it
// (ground-truth logger, monitor): decode_status. A mode_reason that names no avoidance mode
// passes the validator and is refused by the decode (validate.hpp): not a finding.
#include "orcamesh/mesh/messages.hpp"
#include "orcamesh/wire/avoidance_status.hpp"
#include "wire_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orcamesh;
  const auto m = fuzz::receive_valid<orcamesh_msgs::msg::AvoidanceStatusPubSubType>(data, size);
  if (!m) return 0;
  if (const auto d = wire::decode_status(*m)) {
    (void)wire::encode_status(*d, fuzz::context().drone);  // what the decode gives re-encodes
  }
  return 0;
}
