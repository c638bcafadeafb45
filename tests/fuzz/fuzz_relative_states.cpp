// rt/<drone>/relative_states (orcamesh_msgs/RelativeStates) as the avoidance service reads it
// (services/avoidance): decode_relative_states into the AvoidanceNode, fresh own and preferred
// velocities first so that the node decides, and the command and status it would write.
#include "orcamesh/mesh/messages.hpp"
#include "orcamesh/node/avoidance_node.hpp"
#include "orcamesh/wire/avoidance_status.hpp"
#include "orcamesh/wire/relative_states.hpp"
#include "orcamesh/wire/twist.hpp"
#include "wire_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orcamesh;
  const auto m = fuzz::receive_valid<orcamesh_msgs::msg::RelativeStatesPubSubType>(data, size);
  if (!m) return 0;
  const auto snapshot = wire::decode_snapshot(*m);  // the estimator's view of the same sample
  fuzz::expect_decoded(snapshot, "decode_snapshot");
  const auto states = wire::decode_relative_states(*m);
  fuzz::expect_decoded(states, "decode_relative_states");

  node::AvoidanceNode avoid(fuzz::node_params().avoidance);
  const double t = states->stamp_s;
  avoid.on_odometry({t, avoidance::Vec3(0.7, 0.0, 0.0)}, t);
  avoid.on_preferred({t, avoidance::Vec3(0.7, 0.0, 0.0)}, t);
  for (const auto& out : {avoid.on_relative_states(*states, t), avoid.poll(t + 0.2)}) {
    if (!out) continue;
    avoidance::Decision d = out->decision;
    d.stamp_s = out->stamp_s;
    (void)wire::encode_velocity({d.stamp_s, d.cmd_velocity_mps});  // throws only on the service's own bug
    (void)wire::encode_status(d, fuzz::context().drone);
  }
  return 0;
}
