// rt/<drone>/odometry (nav_msgs/Odometry) as the estimator and the avoidance services read it:
// decode_odometry into the EstimatorNode (and the states it would write), decode_own_velocity
// into the AvoidanceNode.
#include "orcamesh/mesh/messages.hpp"
#include "orcamesh/node/avoidance_node.hpp"
#include "orcamesh/node/estimator_node.hpp"
#include "orcamesh/wire/odometry.hpp"
#include "orcamesh/wire/relative_states.hpp"
#include "wire_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orcamesh;
  const auto m = fuzz::receive_valid<nav_msgs::msg::OdometryPubSubType>(data, size);
  if (!m) return 0;
  const auto odom = wire::decode_odometry(*m);
  fuzz::expect_decoded(odom, "decode_odometry");
  const auto own = wire::decode_own_velocity(*m);
  fuzz::expect_decoded(own, "decode_own_velocity");

  node::EstimatorNode est(fuzz::node_params().estimator);
  const double t = odom->stamp_s;
  if (const auto out = est.on_odometry(*odom, t)) {
    (void)wire::encode_relative_states(out->states, fuzz::context().drone);
  }
  est.poll(t + 0.5);
  node::AvoidanceNode avoid(fuzz::node_params().avoidance);
  (void)avoid.on_odometry(*own, t);
  (void)avoid.poll(t + 0.2);
  return 0;
}
