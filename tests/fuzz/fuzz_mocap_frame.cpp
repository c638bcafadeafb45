// rt/world/mocap (orcamesh_msgs/MocapFrame) as the logger and the pilots read it: decode_mocap.
#include "orcamesh/mesh/messages.hpp"
#include "orcamesh/wire/world.hpp"
#include "wire_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orcamesh;
  const auto m = fuzz::receive_valid<orcamesh_msgs::msg::MocapFramePubSubType>(data, size);
  if (!m) return 0;
  const auto s = wire::decode_mocap(*m);
  fuzz::expect_decoded(s, "decode_mocap");
  if (s->names.size() != s->frame.bodies.size()) std::abort();
  (void)wire::encode_mocap(s->frame, s->names, s->source);  // what the decode gives re-encodes
  return 0;
}
