// orcamesh_detector with a camera rig over real DDS (localhost mode, a domain of this test): a
// peer plays drone1's two cameras, the forward one on rt/drone1/camera/image (an empty grey
// image) and the left one on rt/drone1/camera/left/image (drone2's tag 4); every detection
// frame names the camera that took it, and only the left camera's frames hold the tag; the
// frames carry each camera's health: the uniform forward image has no contrast and is judged
// blind, the left one's tag gives it contrast.
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/test_peer/hostile.hpp"
#include "orcamesh/test_peer/received.hpp"
#include "orcamesh/test_peer/service_process.hpp"
#include "orcamesh/test_peer/test_bed.hpp"

namespace mesh = orcamesh::mesh;
namespace peer = orcamesh::test_peer;

namespace {

using ImageT = sensor_msgs::msg::ImagePubSubType;
using DetT = orcamesh_msgs::msg::DetectionsPubSubType;

struct Frame {
  std::uint32_t camera = 99;
  bool tag4 = false;
  float contrast = -1.0F;
  bool blind = false;
};

TEST(DetectorRigOverDds, EveryFrameNamesItsCameraAndItsHealthAndTheSideCameraSeesTheTag) {
  peer::TestBed bed({ORCAMESH_SERVICE_EXE, "--scenario", ORCAMESH_SCENARIO, "--drone", "drone1"}, ORCAMESH_QOS_FILE,
                    "detector_rig_test_peer");
  auto front = bed.peer().make_writer<ImageT>(mesh::topics::rig_camera_image(0, "front"), mesh::QosKind::sensor);
  auto left = bed.peer().make_writer<ImageT>(mesh::topics::rig_camera_image(1, "left"), mesh::QosKind::sensor);
  peer::Received<Frame> frames;
  mesh::ReaderHandlers<orcamesh_msgs::msg::Detections> h;
  h.on_sample = [&frames](const orcamesh_msgs::msg::Detections& d, const mesh::SampleMeta&) {
    Frame f;
    f.camera = d.camera();
    f.contrast = d.image_contrast();
    f.blind = d.camera_blind();
    for (const auto& x : d.detections()) f.tag4 = f.tag4 || (x.tag_id() == 4 && x.other_drone() == "drone2");
    frames.add(mesh::to_seconds(d.header().stamp()), f);
  };
  auto det = bed.peer().make_reader<DetT>(mesh::topics::detections, mesh::QosKind::control, std::move(h));
  peer::Ticker camera(1.0 / 30.0, [&] {
    const double now = mesh::wall_now_s();
    front.write(peer::grey_image("drone1", now, 640, 360));
    left.write(peer::tag_image("drone1", now));
  });
  const auto got = frames.wait_since(mesh::wall_now_s() + 1.0, 20);
  ASSERT_GE(got.size(), 20u) << "no detections from the service";
  int per_camera[2] = {0, 0};
  for (const auto& [stamp, f] : got) {
    ASSERT_LE(f.camera, 1u) << "frame stamped " << stamp;
    ++per_camera[f.camera];
    EXPECT_EQ(f.tag4, f.camera == 1) << "camera " << f.camera << ", frame stamped " << stamp;
    if (f.camera == 0) {
      EXPECT_EQ(f.contrast, 0.0F) << "a uniform grey image, frame stamped " << stamp;
      EXPECT_TRUE(f.blind) << "frame stamped " << stamp;
    } else {
      EXPECT_GT(f.contrast, 20.0F) << "frame stamped " << stamp;
      EXPECT_FALSE(f.blind) << "frame stamped " << stamp;
    }
  }
  EXPECT_GE(per_camera[0], 5);
  EXPECT_GE(per_camera[1], 5);
}

}  // namespace
