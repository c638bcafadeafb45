// orcamesh_detector over real DDS (localhost mode, a domain of this test): a peer plays drone1's
// camera (a 640x360 image of drone2's tag 4 at 30 Hz) and reads the detections. Hostile images
// and stamps are counted and dropped; detections resume from the next genuine image, judged
// from the detections' own stamps (the images' data time), never from the wall clock.
#include <algorithm>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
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
using InfoT = sensor_msgs::msg::CameraInfoPubSubType;
using DetT = orcamesh_msgs::msg::DetectionsPubSubType;

constexpr int kBurst = 20;

struct Frame {
  bool tag4 = false;       // drone2's tag 4 among the detections
  double written_s = 0.0;  // the detector's wall clock when it wrote them
};

class DetectorOverDds : public ::testing::Test {
 protected:
  void SetUp() override {
    bed_.emplace(std::vector<std::string>{ORCAMESH_SERVICE_EXE, "--scenario", ORCAMESH_SCENARIO, "--drone",
                                              "drone1"}, ORCAMESH_QOS_FILE,
                 "detector_test_peer");
    image_ = bed_->peer().make_writer<ImageT>(mesh::topics::camera_image, mesh::QosKind::sensor);
    info_ = bed_->peer().make_writer<InfoT>(mesh::topics::camera_info, mesh::QosKind::status);
    mesh::ReaderHandlers<orcamesh_msgs::msg::Detections> h;
    h.on_sample = [this](const orcamesh_msgs::msg::Detections& d, const mesh::SampleMeta& meta) {
      bool tag4 = false;
      for (const auto& x : d.detections()) tag4 = tag4 || (x.tag_id() == 4 && x.other_drone() == "drone2");
      detections_.add(mesh::to_seconds(d.header().stamp()), {tag4, meta.source_time_s});
    };
    det_ = bed_->peer().make_reader<DetT>(mesh::topics::detections, mesh::QosKind::control, std::move(h));
    info_.write(peer::camera_info("drone1", mesh::wall_now_s()));
    camera_.emplace(1.0 / 30.0, [this] {
      std::lock_guard<std::mutex> lock(camera_mutex_);
      image_.write(peer::tag_image("drone1", mesh::wall_now_s()));
    });
  }

  void TearDown() override { camera_.reset(); }

  /// The hostile round, with the camera held: every image the validator refuses, a small valid
  /// image and a camera_info at each hostile stamp, then a valid image of another size than the
  /// camera's, then `pause_s` without images (so the detector takes that one). Returns the wall
  /// time the camera resumed at: its next image is stamped then or later.
  double send_hostile(double pause_s) {
    std::lock_guard<std::mutex> lock(camera_mutex_);
    const double now = mesh::wall_now_s();
    for (const auto& m : peer::invalid_images("drone1", now)) image_.write(m);
    for (const auto& stamp : peer::hostile_stamps(now, kBurst)) {
      auto img = peer::grey_image("drone1", now, 64, 36);
      img.header().stamp(stamp);
      image_.write(img);
      auto info = peer::camera_info("drone1", now);
      info.header().stamp(stamp);
      info_.write(info);
    }
    image_.write(peer::grey_image("drone1", mesh::wall_now_s(), 64, 36));
    std::this_thread::sleep_for(std::chrono::duration<double>(pause_s));
    return mesh::wall_now_s();
  }

  std::optional<peer::TestBed> bed_;
  mesh::Writer<ImageT> image_;
  mesh::Writer<InfoT> info_;
  mesh::Reader<DetT> det_;
  peer::Received<Frame> detections_;
  std::mutex camera_mutex_;
  std::optional<peer::Ticker> camera_;
};

TEST_F(DetectorOverDds, GivenTheTagInViewThenEveryFrameDetectsDrone2sTag) {
  const auto frames = detections_.wait_since(mesh::wall_now_s() + 1.0, 10);
  ASSERT_GE(frames.size(), 10u) << "no detections from the service";
  for (const auto& [stamp, f] : frames) EXPECT_TRUE(f.tag4) << "frame stamped " << stamp;
}

TEST_F(DetectorOverDds, GivenHostileImagesAndStampsThenItStaysUpCountsEachAndDetectsTheNextGenuineImage) {
  ASSERT_GE(detections_.wait_since(mesh::wall_now_s() + 0.5, 5).size(), 5u) << "no detections before the test";
  const double resumed = send_hostile(0.3);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_TRUE(bed_->service().alive()) << "a hostile image or stamp stopped the detector";
  const auto after = detections_.since(resumed);
  ASSERT_FALSE(after.empty()) << "no detection from genuine images after the hostile ones";
  // Detections carry their image's stamp. The detector takes the newest image it holds, so
  // the first detections after the hostile round are of a genuine image at most 0.2 s older
  // than their writing, and of the first 0.2 s after the camera resumed unless the detector
  // itself first ran later (a stall of this machine, which its write time shows). Every one
  // sees the tag and none carries a hostile stamp.
  const auto& [first_stamp, first] = after.front();
  EXPECT_GE(first_stamp, first.written_s - 0.2);
  EXPECT_LE(first_stamp - resumed, std::max(0.2, first.written_s - resumed));
  for (const auto& [stamp, f] : after) {
    EXPECT_LT(stamp, resumed + 30.0) << "a detection stamped with a hostile stamp";
    EXPECT_TRUE(f.tag4) << "frame stamped " << stamp;
  }
  const auto stopped = bed_->service().stop();
  EXPECT_TRUE(stopped.clean) << "the detector must exit cleanly on SIGTERM";
  const auto c = peer::counters_of(stopped.out, "detector");
  ASSERT_TRUE(c.has_value()) << stopped.out;
  // Each refused at reception: 3 invalid images, and an image and a camera_info at each of the
  // 1 + kBurst hostile stamps; the image of the wrong size by the node.
  EXPECT_GE(c->get("rejected_samples").value_or(-1), 3 + 2 * (1 + kBurst)) << stopped.out;
  EXPECT_GE(c->get("bad_images").value_or(-1), 1) << stopped.out;
  EXPECT_EQ(c->get("refused_decode").value_or(-1), 0) << stopped.out;
}

}  // namespace
