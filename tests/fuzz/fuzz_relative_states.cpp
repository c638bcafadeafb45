// rt/<drone>/relative_states (orcamesh_msgs/RelativeStates) as the avoidance service reads it
// (services/avoidance): decode_relative_states into the AvoidanceNode, fresh own and preferred
// velocities first so that the node decides, and the command and status it would write.
#include <cmath>
#include <cstdlib>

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

  // The shipped avoidance, and one whose gaze turns a three-camera rig and reads the blind
  // cameras (GazeParams::image_blindness).
  node::AvoidanceNodeParams gazing = fuzz::node_params().avoidance;
  gazing.gaze.enabled = true;
  gazing.gaze.image_blindness = true;
  gazing.gaze.attend_camera_yaw_rad = {0.0, M_PI / 2.0, -M_PI / 2.0};
  gazing.gaze.attend_camera_hfov_rad = {1.6, 1.6, 1.6};
  for (const node::AvoidanceNodeParams& params : {fuzz::node_params().avoidance, gazing}) {
    node::AvoidanceNode avoid(params);
    const double t = states->stamp_s;
    avoid.on_odometry({t, avoidance::Vec3(0.7, 0.0, 0.0)}, t, 0.3);
    avoid.on_preferred({t, avoidance::Vec3(0.7, 0.0, 0.0)}, t);
    for (const auto& out : {avoid.on_relative_states(*states, t), avoid.poll(t + 0.2)}) {
      if (!out) continue;
      if (!std::isfinite(out->yaw_rate_radps) || std::abs(out->yaw_rate_radps) > params.gaze.max_rate_radps) {
        std::abort();  // the gaze's promise: a finite rate within its bound, whatever the states
      }
      avoidance::Decision d = out->decision;
      d.stamp_s = out->stamp_s;
      // Throws only on the service's own bug.
      (void)wire::encode_velocity({d.stamp_s, d.cmd_velocity_mps}, out->yaw_rate_radps);
      (void)wire::encode_status(d, fuzz::context().drone);
    }
  }
  return 0;
}
