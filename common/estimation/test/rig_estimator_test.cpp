// The estimator with a camera rig: detections of each camera are placed with that camera's
// intrinsics and mount (EstimatorParams::mount), checked against a projection written here,
// independent of the model code.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "orcamesh/estimation/relative_estimator.hpp"

namespace orcamesh::estimation {
namespace {

// A forward camera and a left one (yaw 90 deg), of different resolutions.
EstimatorParams rig_params() {
  EstimatorParams p;
  p.own_drone = "drone1";
  p.camera = vision::CameraModel::from_horizontal_fov(640, 360, 92.0 * M_PI / 180.0);
  p.t_body_camera_m = Vec3(0.16, 0.0, 0.0);
  CameraMount left;
  left.camera = vision::CameraModel::from_horizontal_fov(320, 180, 92.0 * M_PI / 180.0);
  left.t_body_camera_m = Vec3(0.0, 0.16, 0.0);
  left.r_body_camera = Eigen::AngleAxisd(M_PI / 2.0, Vec3::UnitZ()).toRotationMatrix() * geometry::rotation_body_camera();
  p.more_cameras.push_back(left);
  p.hull_offset_m = 0.0;
  return p;
}

// Pixel and range of a point p_rel (world, drone1 level with yaw `yaw`) in camera `mount`.
Eigen::Vector3d project(const CameraMount& m, double yaw, const Vec3& p_rel) {
  const Mat3 r_wb = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 sight = p_rel - r_wb * m.t_body_camera_m;
  const Vec3 q = m.r_body_camera.transpose() * r_wb.transpose() * sight;
  return {m.camera.fx_px * q.x() / q.z() + m.camera.cx_px, m.camera.fy_px * q.y() / q.z() + m.camera.cy_px,
          sight.norm()};
}

TEST(RigEstimator, ThePredictionOfEachCameraIsItsOwnProjectionAndTheInverseGoesBack) {
  const EstimatorParams p = rig_params();
  const Vec3 p_rel(0.5, 3.0, 0.2);  // to the left: only the left camera sees it
  const Mat3 r_wb = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  Eigen::Vector3d uvd;
  ASSERT_TRUE(predict_detection(p, r_wb, p_rel, Vec3::Zero(), Vec3::Zero(), 0.0, uvd, nullptr, 1));
  const Eigen::Vector3d expected = project(p.mount(1), 0.3, p_rel);
  EXPECT_LT((uvd - expected).norm(), 1e-9);
  EXPECT_LT((invert_detection(p, r_wb, uvd, nullptr, 1) - p_rel).norm(), 1e-9);
  // The forward camera, turned 0.3 rad left, has it behind its image plane or outside: a
  // prediction for camera 0 is a different pixel.
  Eigen::Vector3d uvd0;
  if (predict_detection(p, r_wb, p_rel, Vec3::Zero(), Vec3::Zero(), 0.0, uvd0, nullptr, 0)) {
    EXPECT_GT((uvd0 - uvd).head<2>().norm(), 100.0);
  }
  EXPECT_THROW(predict_detection(p, r_wb, p_rel, Vec3::Zero(), Vec3::Zero(), 0.0, uvd, nullptr, 2), std::out_of_range);
}

TEST(RigEstimator, AFilterFedOnlyBySideCameraFramesTracksTheDroneOnTheLeft) {
  RelativeEstimator est(rig_params());
  const Vec3 p_rel(0.4, 2.5, 0.1);
  const CameraMount left = est.params().mount(1);
  for (int k = 0; k < 60; ++k) {
    const double t = k / 30.0;
    est.add_odometry({t, Vec3::Zero(), Quat::Identity()});
    vision::DetectionFrame f;
    f.stamp_s = t;
    f.camera = 1;
    vision::TagDetection d;
    d.tag_id = 4;
    d.drone = "drone2";
    const Eigen::Vector3d z = project(left, 0.0, p_rel);
    d.centre_px = z.head<2>();
    d.distance_m = z.z();
    f.detections.push_back(d);
    const FrameOutcome o = est.add_detections(f);
    ASSERT_EQ(o.frame, Outcome::kApplied);
    ASSERT_EQ(o.detections[0], Outcome::kApplied);
  }
  const Snapshot s = est.snapshot();
  ASSERT_EQ(s.tracks.size(), 1u);
  EXPECT_LT((s.tracks[0].p_rel_world_m - p_rel).norm(), 0.02);
}

TEST(RigEstimator, AFrameFromACameraTheRigDoesNotHaveIsCountedAndDropped) {
  RelativeEstimator est(rig_params());
  est.add_odometry({0.0, Vec3::Zero(), Quat::Identity()});
  vision::DetectionFrame f;
  f.stamp_s = 0.01;
  f.camera = 2;
  f.detections.resize(1);
  f.detections[0].drone = "drone2";
  f.detections[0].distance_m = 2.0;
  const FrameOutcome o = est.add_detections(f);
  EXPECT_EQ(o.frame, Outcome::kRejectedCamera);
  EXPECT_EQ(o.detections[0], Outcome::kRejectedCamera);
  EXPECT_EQ(est.counters().rejected_camera, 1u);
  EXPECT_EQ(est.counters().rejected_non_finite, 0u);
  EXPECT_TRUE(est.snapshot().tracks.empty());
  f.camera = -1;
  EXPECT_EQ(est.add_detections(f).frame, Outcome::kRejectedCamera);
  EXPECT_EQ(est.counters().rejected_camera, 2u);
}

// Frames of one camera, 30 Hz from `from_s` for `seconds`, judged blind or not.
void feed_frames(RelativeEstimator& est, int camera, double from_s, double seconds, bool blind) {
  for (int k = 0; k * (1.0 / 30.0) < seconds - 1e-9; ++k) {
    vision::DetectionFrame f;
    f.stamp_s = from_s + k / 30.0;
    f.camera = camera;
    f.camera_blind = blind;
    f.image_contrast = blind ? 3.0 : 45.0;
    ASSERT_EQ(est.add_detections(f).frame, Outcome::kApplied);
  }
}

TEST(RigEstimator, ACameraWhoseFramesAreBlindForCameraBlindAfterSIsReportedUntilOneFrameSees) {
  EstimatorParams p = rig_params();
  p.camera_blind_after_s = 0.5;
  RelativeEstimator est(p);
  est.add_odometry({0.0, Vec3::Zero(), Quat::Identity()});
  // The left camera blind, the front seeing, interleaved as a rig's frames come.
  for (int k = 0; k < 15; ++k) {  // 0 .. 0.467 s: under 0.5 s of blind frames
    feed_frames(est, 0, k / 30.0, 1.0 / 30.0, false);
    feed_frames(est, 1, k / 30.0 + 0.001, 1.0 / 30.0, true);
  }
  EXPECT_EQ(est.snapshot().blind_cameras, 0u) << "not yet: 0.467 s of blind frames";
  feed_frames(est, 1, 0.52, 1.0 / 30.0, true);  // the run now spans 0.52 s
  EXPECT_EQ(est.snapshot().blind_cameras, 0b10u);
  feed_frames(est, 0, 0.53, 1.0 / 30.0, true);  // one blind front frame is no run yet
  EXPECT_EQ(est.snapshot().blind_cameras, 0b10u);
  feed_frames(est, 1, 0.54, 1.0 / 30.0, false);  // one frame that could see clears it
  EXPECT_EQ(est.snapshot().blind_cameras, 0u);
  // A frame refused for its camera index says nothing about any camera.
  vision::DetectionFrame other;
  other.stamp_s = 0.55;
  other.camera = 5;
  other.camera_blind = true;
  EXPECT_EQ(est.add_detections(other).frame, Outcome::kRejectedCamera);
  EXPECT_EQ(est.snapshot().blind_cameras, 0u) << "the refused frame is no camera's";
  feed_frames(est, 0, 0.56, 0.6, true);
  EXPECT_EQ(est.snapshot().blind_cameras, 0b01u) << "the front's run since 0.53 s";
  // Its frames stop, the left camera's go on: after camera_blind_after_s the front is no longer
  // known to be blind.
  feed_frames(est, 1, 1.17, 0.4, false);
  EXPECT_EQ(est.snapshot().blind_cameras, 0b01u) << "0.4 s after its last frame";
  feed_frames(est, 1, 1.57, 0.2, false);
  EXPECT_EQ(est.snapshot().blind_cameras, 0u) << "0.6 s after its last frame";
  // Blind frames with a gap longer than camera_blind_after_s are two runs, each too short.
  feed_frames(est, 0, 1.8, 0.3, true);
  feed_frames(est, 0, 2.7, 0.3, true);
  EXPECT_EQ(est.snapshot().blind_cameras, 0u);
  feed_frames(est, 0, 3.0, 0.3, true);  // the second run now spans 0.57 s
  EXPECT_EQ(est.snapshot().blind_cameras, 0b01u);

  p.camera_blind_after_s = 0.0;  // never reported
  RelativeEstimator never(p);
  never.add_odometry({0.0, Vec3::Zero(), Quat::Identity()});
  feed_frames(never, 0, 0.0, 2.0, true);
  EXPECT_EQ(never.snapshot().blind_cameras, 0u);
  p.camera_blind_after_s = -1.0;
  try {
    p.validate();
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("camera_blind_after_s"), std::string::npos) << e.what();
  }
}

TEST(RigEstimator, AMountThatIsNoRotationFailsValidationNamingTheField) {
  EstimatorParams p = rig_params();
  p.more_cameras[0].r_body_camera(0, 0) = 2.0;
  try {
    p.validate();
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("more_cameras[0].r_body_camera"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace orcamesh::estimation
