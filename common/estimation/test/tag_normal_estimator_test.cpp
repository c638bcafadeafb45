// "Tags by their normals" (EstimatorParams::tag_normal_placement): a seen drone placed behind
// each tag along the tag's face normal, estimated from its corners. The tags here sit on the
// four vertical faces of a cube around the other drone's centre, as the simulator's do, and are
// projected by code written here, independent of the model code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "orcamesh/estimation/relative_estimator.hpp"

namespace orcamesh::estimation {
namespace {

constexpr double kTagSize = 0.2;
constexpr double kHull = 0.125;  // the cube's half edge: 10/8 of the tag, halved

EstimatorParams params(bool by_normals) {
  EstimatorParams p;
  p.own_drone = "drone1";
  p.camera = vision::CameraModel::from_horizontal_fov(640, 360, 92.0 * M_PI / 180.0);
  p.t_body_camera_m = Vec3(0.16, 0.0, 0.0);
  p.hull_offset_m = kHull;
  p.tag_normal_placement = by_normals;
  return p;
}

Mat3 yaw_rotation(double yaw) { return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix(); }

// The detections drone1's forward camera makes of drone2's tags: drone2's centre at p_rel
// (world, from drone1), its heading `yaw`; drone1's attitude r_wb. Only faces turned to the
// camera by more than 15 degrees and wholly in the image are seen.
std::vector<vision::TagDetection> seen_tags(const EstimatorParams& p, const Mat3& r_wb, const Vec3& p_rel, double yaw) {
  const CameraMount m = p.mount(0);
  const Vec3 c = r_wb * m.t_body_camera_m;
  const Mat3 r_cw = (r_wb * m.r_body_camera).transpose();
  std::vector<vision::TagDetection> out;
  const Vec3 normals[4] = {Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitX(), -Vec3::UnitY()};
  for (int f = 0; f < 4; ++f) {
    const Vec3 n = yaw_rotation(yaw) * normals[f];
    const Vec3 centre = p_rel + kHull * n;
    if (n.dot((c - centre).normalized()) < std::sin(15.0 * M_PI / 180.0)) continue;
    const Vec3 right = Vec3::UnitZ().cross(n), up = Vec3::UnitZ();
    const double h = 0.5 * kTagSize;
    const Vec3 corners[4] = {centre - h * right - h * up, centre + h * right - h * up, centre + h * right + h * up,
                             centre - h * right + h * up};
    vision::TagDetection d;
    d.tag_id = 4 + f;
    d.drone = "drone2";
    d.tag_size_m = kTagSize;
    bool in_view = m.camera.project(r_cw * (centre - c), d.centre_px);
    for (int k = 0; k < 4; ++k) {
      in_view = m.camera.project(r_cw * (corners[k] - c), d.corners_px[k]) && in_view;
      in_view = in_view && d.corners_px[k].x() >= 0 && d.corners_px[k].x() <= m.camera.width_px &&
                d.corners_px[k].y() >= 0 && d.corners_px[k].y() <= m.camera.height_px;
    }
    d.distance_m = (centre - c).norm();
    if (in_view) out.push_back(d);
  }
  return out;
}

TEST(TagNormalPlacement, TheOffsetIsTheFacesNormalTimesTheHullLevelledInWorldAxes) {
  const EstimatorParams p = params(true);
  // drone1 pitched and rolled a little, turned 0.4 rad; drone2 ahead, turned so that two faces show.
  const Mat3 r_wb = yaw_rotation(0.4) * Eigen::AngleAxisd(0.08, Vec3::UnitY()).toRotationMatrix() *
                    Eigen::AngleAxisd(-0.05, Vec3::UnitX()).toRotationMatrix();
  const Vec3 p_rel = r_wb * Vec3(1.4, 0.1, 0.0);
  const double yaw = 0.4 + M_PI + 0.7;
  const std::vector<vision::TagDetection> tags = seen_tags(p, r_wb, p_rel, yaw);
  ASSERT_EQ(tags.size(), 2u);
  for (const vision::TagDetection& d : tags) {
    const std::optional<Vec3> o = tag_offset_world(p, r_wb, d);
    ASSERT_TRUE(o.has_value());
    const Vec3 normals[4] = {Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitX(), -Vec3::UnitY()};
    EXPECT_LT((*o - kHull * yaw_rotation(yaw) * normals[d.tag_id - 4]).norm(), 1e-6) << d.tag_id;
    // The model's prediction of the tag with that offset is the tag, and its inverse is drone2.
    Eigen::Vector3d uvd;
    ASSERT_TRUE(predict_detection(p, r_wb, p_rel, Vec3::Zero(), Vec3::Zero(), 0.0, uvd, nullptr, 0, o));
    EXPECT_LT((uvd.head<2>() - d.centre_px).norm(), 1e-6);
    EXPECT_NEAR(uvd.z(), d.distance_m, 1e-9);
    const Eigen::Vector3d z(d.centre_px.x(), d.centre_px.y(), d.distance_m);
    EXPECT_LT((invert_detection(p, r_wb, z, nullptr, 0, o) - p_rel).norm(), 1e-6);
  }
  EXPECT_FALSE(tag_offset_world(params(false), r_wb, tags[0]).has_value()) << "off: the line-of-sight model";
  vision::TagDetection no_corners = tags[0];
  no_corners.corners_px[1].y() = std::nan("");
  EXPECT_FALSE(tag_offset_world(p, r_wb, no_corners).has_value()) << "no normal: the line-of-sight model";
  EstimatorParams bad = p;
  bad.tag_normal_sigma_rad = 0.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

struct Flight {
  Counters counters;
  double worst_velocity_error_mps = 0.0;  // after the first second
  double final_position_error_m = 0.0;
  std::size_t frames_with_two_tags = 0;
};

// drone1 hovers; drone2 starts at p0 with velocity v and heading yaw0 turning at yaw_rate,
// seen at 30 Hz with odometry at 60 Hz, for `seconds`; every corner and centre moved by
// Gaussian noise of pixel_noise_px (seeded).
Flight fly(bool by_normals, const Vec3& p0, const Vec3& v, double yaw0, double yaw_rate, double seconds,
           double pixel_noise_px = 0.0) {
  RelativeEstimator est(params(by_normals));
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, pixel_noise_px > 0.0 ? pixel_noise_px : 1.0);
  auto jitter = [&](Eigen::Vector2d& px) {
    if (pixel_noise_px > 0.0) px += Eigen::Vector2d(noise(rng), noise(rng));
  };
  Flight out;
  const int steps = static_cast<int>(seconds * 60.0);
  for (int k = 0; k <= steps; ++k) {
    const double t = k / 60.0;
    est.add_odometry({t, Vec3::Zero(), Quat::Identity()});
    if (k % 2 != 0) continue;
    vision::DetectionFrame f;
    f.stamp_s = t;
    f.detections = seen_tags(est.params(), Mat3::Identity(), p0 + v * t, yaw0 + yaw_rate * t);
    if (f.detections.size() == 2) ++out.frames_with_two_tags;
    for (vision::TagDetection& d : f.detections) {
      jitter(d.centre_px);
      for (Eigen::Vector2d& c : d.corners_px) jitter(c);
    }
    est.add_detections(f);
    const Snapshot s = est.snapshot();
    if (t > 1.0 && s.tracks.size() == 1) {
      out.worst_velocity_error_mps =
          std::max(out.worst_velocity_error_mps, (s.tracks[0].v_other_world_mps - v).norm());
    }
  }
  const Snapshot s = est.snapshot();
  out.final_position_error_m = s.tracks.empty() ? 1e9 : (s.tracks[0].p_rel_world_m - (p0 + v * seconds)).norm();
  out.counters = est.counters();
  return out;
}

TEST(TagNormalPlacement, GivenTwoTagsOfAHoveringDroneSeenObliquelyWhenPlacedByTheirNormalsThenEveryOneIsTaken) {
  // drone2 1.2 m ahead, turned 45 degrees: its front and a side face are seen 45 degrees off.
  const Flight by_normals = fly(true, Vec3(1.4, 0.05, 0.0), Vec3::Zero(), M_PI + M_PI / 4.0, 0.0, 3.0);
  EXPECT_EQ(by_normals.frames_with_two_tags, 91u);
  EXPECT_EQ(by_normals.counters.rejected_gate_detection, 0u);
  EXPECT_EQ(by_normals.counters.tracks_reinitialised, 0u);
  EXPECT_LT(by_normals.final_position_error_m, 0.01);
  EXPECT_LT(by_normals.worst_velocity_error_mps, 0.05);
  // The paper's model places the two tags 2 h sin 45 = 18 cm apart across the line of sight and
  // cannot take both.
  const Flight along_sight = fly(false, Vec3(1.4, 0.05, 0.0), Vec3::Zero(), M_PI + M_PI / 4.0, 0.0, 3.0);
  EXPECT_GT(along_sight.counters.rejected_gate_detection, 30u);
}

TEST(TagNormalPlacement, GivenADroneTurningAsItCrossesTheViewThenItsVelocityStaysTrueWhileTheSeenFacesChange) {
  // Corners 0.3 px off (the rendered frames' are within half a pixel): the normals are noisy.
  const Vec3 v(-0.3, 0.25, 0.05);
  const Flight f = fly(true, Vec3(2.2, -0.4, 0.0), v, M_PI - 0.6, 0.8, 3.0, 0.3);
  EXPECT_GT(f.frames_with_two_tags, 20u) << "the faces seen change during the flight";
  EXPECT_LT(f.counters.rejected_gate_detection, 3u);
  EXPECT_LT(f.worst_velocity_error_mps, 0.2);
  EXPECT_LT(f.final_position_error_m, 0.05);
  // Along the line of sight the changing faces move the point across it, read as velocity.
  const Flight along_sight = fly(false, Vec3(2.2, -0.4, 0.0), v, M_PI - 0.6, 0.8, 3.0, 0.3);
  EXPECT_GT(along_sight.worst_velocity_error_mps, 3.0 * f.worst_velocity_error_mps);
  EXPECT_GT(along_sight.counters.rejected_gate_detection, 20u);
}

}  // namespace
}  // namespace orcamesh::estimation
