// The detector node's decisions about time: which images it detects and when it forgets the
// tags it tracks.
#include "orcamesh/node/detector_node.hpp"

#include <climits>
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace orcamesh::node {
namespace {

constexpr double kT0 = 1.7e9;

DetectorNodeParams params() {
  DetectorNodeParams p;
  p.core.camera = vision::CameraModel::from_horizontal_fov(64, 36, 92.0 * M_PI / 180.0);
  p.core.full_frame_period = 3;
  return p;
}

TEST(DetectorNode, GivenImagesInOrderThenEveryOneIsDetectedAlsoWhenEmpty) {
  DetectorNode node(params());
  const cv::Mat grey(36, 64, CV_8UC1, cv::Scalar(128));
  for (int k = 0; k < 10; ++k) {
    const double stamp = kT0 + k / 30.0;
    const auto f = node.on_image(grey, stamp, stamp + 0.002);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->stamp_s, stamp);
    EXPECT_TRUE(f->detections.empty());
  }
  EXPECT_EQ(node.counters().detected, 10u);
  EXPECT_EQ(node.counters().images_in, 10u);
}

TEST(DetectorNode, GivenTheNodeOfARigCameraThenEveryFrameNamesThatCamera) {
  DetectorNodeParams p = params();
  p.camera = 2;
  DetectorNode node(p);
  const cv::Mat grey(36, 64, CV_8UC1, cv::Scalar(128));
  const auto f = node.on_image(grey, kT0, kT0 + 0.002);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->camera, 2);
  EXPECT_EQ(DetectorNode(params()).on_image(grey, kT0, kT0 + 0.002)->camera, 0);
  p.camera = 8;
  EXPECT_THROW(DetectorNode{p}, std::invalid_argument);
}

TEST(DetectorNode, GivenStaleAheadOrOutOfOrderImagesThenSkippedAndCounted) {
  DetectorNode node(params());
  const cv::Mat grey(36, 64, CV_8UC1, cv::Scalar(128));
  ASSERT_TRUE(node.on_image(grey, kT0, kT0 + 0.002));
  EXPECT_FALSE(node.on_image(grey, kT0 - 0.01, kT0 + 0.003));         // out of order
  EXPECT_FALSE(node.on_image(grey, kT0, kT0 + 0.004));                // duplicate
  EXPECT_FALSE(node.on_image(grey, kT0 + 0.1, kT0 + 0.25));           // 0.15 s old when taken
  EXPECT_FALSE(node.on_image(grey, double(INT32_MAX), kT0 + 0.3));    // far ahead
  EXPECT_FALSE(node.on_image(grey, std::nan(""), kT0 + 0.3));         // no time at all
  EXPECT_TRUE(node.on_image(grey, kT0 + 0.3, kT0 + 0.302));           // genuine: detected
  const auto& c = node.counters();
  EXPECT_EQ(c.skipped_out_of_order, 2u);
  EXPECT_EQ(c.skipped_too_old, 2u);
  EXPECT_EQ(c.skipped_stamp_ahead, 1u);
  EXPECT_EQ(c.detected, 2u);
}

TEST(DetectorNode, GivenAGapInTheImagesThenTheNextSearchIsAFullFrame) {
  DetectorNode node(params());
  const cv::Mat grey(36, 64, CV_8UC1, cv::Scalar(128));
  for (int k = 0; k < 4; ++k) ASSERT_TRUE(node.on_image(grey, kT0 + k / 30.0, kT0 + k / 30.0 + 0.002));
  const auto f = node.on_image(grey, kT0 + 2.0, kT0 + 2.002);  // the camera was gone 1.9 s
  ASSERT_TRUE(f);
  EXPECT_EQ(f->search, vision::SearchMode::kFullFrame);
  EXPECT_EQ(node.counters().tracking_resets, 1u);
}

TEST(DetectorNode, GivenAnImageOfTheWrongSizeThenCountedBadAndNothingReturned) {
  DetectorNode node(params());
  const cv::Mat wrong(10, 10, CV_8UC1, cv::Scalar(0));
  EXPECT_FALSE(node.on_image(wrong, kT0, kT0));
  EXPECT_EQ(node.counters().bad_images, 1u);
}

TEST(DetectorNode, GivenCameraInfoThatDiffersThenReportedOnceKeptCountedAndNeverApplied) {
  DetectorNode node(params());
  const vision::CameraModel same = params().core.camera;
  vision::CameraModel other = same;
  other.fx_px += 5.0;
  EXPECT_EQ(node.on_camera_info(same), CameraInfoCheck::kSame);
  EXPECT_EQ(node.on_camera_info(other), CameraInfoCheck::kNewMismatch);
  EXPECT_EQ(node.on_camera_info(other), CameraInfoCheck::kKnownMismatch);
  EXPECT_EQ(node.on_camera_info(std::nullopt), CameraInfoCheck::kNewMismatch);
  EXPECT_EQ(node.on_camera_info(std::nullopt), CameraInfoCheck::kKnownMismatch);
  EXPECT_EQ(node.counters().camera_info_seen, 5u);
  EXPECT_EQ(node.counters().camera_info_mismatches, 4u);
  EXPECT_EQ(node.detector().params().camera.fx_px, same.fx_px);
}

TEST(DetectorNode, GivenEverNewCameraInfosThenTheRememberedKindsStayBoundedAndEachIsCounted) {
  DetectorNode node(params());
  vision::CameraModel other = params().core.camera;
  for (int i = 0; i < 1000; ++i) {
    other.fx_px = params().core.camera.fx_px + 1.0 + i;  // a hostile peer: every one different
    EXPECT_EQ(node.on_camera_info(other), CameraInfoCheck::kNewMismatch);
  }
  EXPECT_EQ(node.counters().camera_info_mismatches, 1000u);
  // The first kinds are still recognised; past the bound nothing more is kept.
  other.fx_px = params().core.camera.fx_px + 1.0;
  EXPECT_EQ(node.on_camera_info(other), CameraInfoCheck::kKnownMismatch);
  other.fx_px = params().core.camera.fx_px + 1.0 + 500;
  EXPECT_EQ(node.on_camera_info(other), CameraInfoCheck::kNewMismatch);
}

}  // namespace
}  // namespace orcamesh::node
