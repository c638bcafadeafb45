// rt/<drone>/detections (orcamesh_msgs/Detections) as the estimator service reads it
// (services/estimator): decode_detections into the EstimatorNode after a fresh odometry
// sample, and the relative states it would write (with the service's tag id map); also with
// tag_normal_placement, which reads the corners.
#include <map>
#include <string>

#include "orcamesh/mesh/messages.hpp"
#include "orcamesh/node/estimator_node.hpp"
#include "orcamesh/wire/detections.hpp"
#include "orcamesh/wire/relative_states.hpp"
#include "wire_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orcamesh;
  const auto m = fuzz::receive_valid<orcamesh_msgs::msg::DetectionsPubSubType>(data, size);
  if (!m) return 0;
  const auto s = wire::decode_detections(*m);
  fuzz::expect_decoded(s, "decode_detections");

  std::map<std::string, int> tag_of;
  for (const auto& det : s->frame.detections) {
    if (!det.drone.empty()) tag_of[det.drone] = det.tag_id;
  }
  // The shipped estimator, and one placing drones by their tags' normals (the corners' path).
  node::EstimatorNodeParams by_normals = fuzz::node_params().estimator;
  by_normals.core.tag_normal_placement = true;
  for (const node::EstimatorNodeParams& params : {fuzz::node_params().estimator, by_normals}) {
    node::EstimatorNode est(params);
    const double t = s->frame.stamp_s;
    estimation::OdometrySample odom;
    odom.stamp_s = t;
    odom.v_world_mps = estimation::Vec3(0.7, 0.0, 0.0);
    (void)est.on_odometry(odom, t);
    for (const auto& out : {est.on_detections(s->frame, t), est.on_detections(s->frame, t + 0.033)}) {
      if (out) (void)wire::encode_relative_states(out->states, fuzz::context().drone, tag_of);
    }
    est.poll(t + 0.5);
  }
  return 0;
}
