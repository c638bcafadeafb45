// rt/<drone>/preferred_velocity and rt/<drone>/cmd_velocity (geometry_msgs/TwistStamped):
// decode_velocity into the AvoidanceNode (the pilot's preferred velocity), decode_command into
// the EstimatorNode (the drone's own command).
#include "orcamesh/mesh/messages.hpp"
#include "orcamesh/node/avoidance_node.hpp"
#include "orcamesh/node/estimator_node.hpp"
#include "orcamesh/wire/twist.hpp"
#include "wire_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orcamesh;
  const auto m = fuzz::receive_valid<geometry_msgs::msg::TwistStampedPubSubType>(data, size);
  if (!m) return 0;
  const auto preferred = wire::decode_velocity(*m);
  fuzz::expect_decoded(preferred, "decode_velocity");
  const auto command = wire::decode_command(*m);
  fuzz::expect_decoded(command, "decode_command");

  const double t = preferred->stamp_s;
  node::AvoidanceNode avoid(fuzz::node_params().avoidance);
  (void)avoid.on_odometry({t, avoidance::Vec3::Zero()}, t);
  (void)avoid.on_preferred(*preferred, t);
  (void)avoid.poll(t + 0.2);
  node::EstimatorNode est(fuzz::node_params().estimator);
  est.on_command(*command, t);
  est.poll(t + 0.5);
  return 0;
}
