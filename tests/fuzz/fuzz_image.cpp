// rt/<drone>/camera/image_raw (sensor_msgs/Image) as the detector service reads it
// (services/detector): decode_grey and decode_stamp, then the DetectorNode and the Detections it
// would write. The node lives for the whole run, as in the service (its AprilTag detector is
// expensive to build); its camera is the seeds' 64 x 36 px, so that small images reach AprilTag.
#include <opencv2/core.hpp>

#include "orcamesh/mesh/messages.hpp"
#include "orcamesh/node/detector_node.hpp"
#include "orcamesh/wire/detections.hpp"
#include "orcamesh/wire/image.hpp"
#include "orcamesh/wire/time.hpp"
#include "wire_harness.hpp"

namespace {
orcamesh::node::DetectorNode& detector() {
  static orcamesh::node::DetectorNode node = [] {
    orcamesh::node::DetectorNodeParams p = orcamesh::fuzz::node_params().detector;
    p.core.camera = orcamesh::vision::CameraModel{60.0, 60.0, 32.0, 18.0, 64, 36};
    return orcamesh::node::DetectorNode(p);
  }();
  return node;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orcamesh;
  const auto m = fuzz::receive_valid<sensor_msgs::msg::ImagePubSubType>(data, size);
  if (!m) return 0;
  cv::Mat storage;
  const auto grey = wire::decode_grey(*m, storage);
  const auto stamp = wire::decode_stamp(m->header().stamp());
  if (!stamp) std::abort();  // the validator checked the stamp
  if (!grey) return 0;       // OpenCV may refuse a layout (image.hpp): the service counts it
  if (grey->type() != CV_8UC1 || grey->cols != static_cast<int>(m->width()) ||
      grey->rows != static_cast<int>(m->height())) {
    std::abort();
  }
  const node::DetectorNodeParams& p = detector().params();
  if (const auto f = detector().on_image(*grey, *stamp, *stamp)) {
    (void)wire::encode_detections(*f, {fuzz::context().drone, p.core.family, p.core.camera.width_px,
                                       p.core.camera.height_px});
  }
  return 0;
}
