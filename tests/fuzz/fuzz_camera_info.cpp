// rt/<drone>/camera/camera_info (sensor_msgs/CameraInfo) as the detector service reads it:
// decode_camera_info, compared by a DetectorNode with the scenario's camera (never applied).
#include "orcamesh/mesh/messages.hpp"
#include "orcamesh/node/detector_node.hpp"
#include "orcamesh/wire/camera_info.hpp"
#include "wire_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orcamesh;
  const auto m = fuzz::receive_valid<sensor_msgs::msg::CameraInfoPubSubType>(data, size);
  if (!m) return 0;
  const auto cam = wire::decode_camera_info(*m);
  // A CameraInfo may pass the validator and still be an invalid pinhole (cx outside the image):
  // the detector sees it as std::nullopt and warns.
  static node::DetectorNode det(fuzz::node_params().detector);
  (void)det.on_camera_info(cam ? std::optional<vision::CameraModel>(*cam) : std::nullopt);
  return 0;
}
