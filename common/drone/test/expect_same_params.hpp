#pragma once
// Test helper (drone_test, trial_test): two PipelineParams are the same, field by field and
// exactly, for every field make_pipeline_params sets (the others are the cores' defaults in both).

#include <gtest/gtest.h>

#include "orcamesh/drone/pipeline_params.hpp"

namespace orcamesh::drone::testing {

inline void expect_same_camera(const vision::CameraModel& a, const vision::CameraModel& b) {
  EXPECT_EQ(a.fx_px, b.fx_px);
  EXPECT_EQ(a.fy_px, b.fy_px);
  EXPECT_EQ(a.cx_px, b.cx_px);
  EXPECT_EQ(a.cy_px, b.cy_px);
  EXPECT_EQ(a.width_px, b.width_px);
  EXPECT_EQ(a.height_px, b.height_px);
}

inline void expect_same_params(const PipelineParams& a, const PipelineParams& b) {
  EXPECT_EQ(a.drone, b.drone);
  const vision::TagDetectorParams &da = a.detector, &db = b.detector;
  EXPECT_EQ(da.family, db.family);
  EXPECT_EQ(da.decimate, db.decimate);
  EXPECT_EQ(da.quad_sigma, db.quad_sigma);
  EXPECT_EQ(da.min_decision_margin, db.min_decision_margin);
  EXPECT_EQ(da.full_frame_period, db.full_frame_period);
  EXPECT_EQ(da.drop_unmapped_tags, db.drop_unmapped_tags);
  EXPECT_EQ(da.tag_sizes_m, db.tag_sizes_m);
  EXPECT_EQ(da.tag_to_drone, db.tag_to_drone);
  expect_same_camera(da.camera, db.camera);
  const estimation::EstimatorParams &ea = a.estimator, &eb = b.estimator;
  EXPECT_EQ(ea.own_drone, eb.own_drone);
  expect_same_camera(ea.camera, eb.camera);
  EXPECT_EQ(ea.t_body_camera_m, eb.t_body_camera_m);
  EXPECT_EQ(ea.velocity_gain_per_s, eb.velocity_gain_per_s);
  EXPECT_EQ(ea.command_timeout_s, eb.command_timeout_s);
  EXPECT_EQ(ea.pixel_sigma_px, eb.pixel_sigma_px);
  EXPECT_EQ(ea.distance_sigma_abs_m, eb.distance_sigma_abs_m);
  EXPECT_EQ(ea.distance_sigma_rel, eb.distance_sigma_rel);
  EXPECT_EQ(ea.other_accel_psd, eb.other_accel_psd);
  EXPECT_EQ(ea.hull_offset_m, eb.hull_offset_m);
  EXPECT_EQ(ea.tag_normal_placement, eb.tag_normal_placement);
  EXPECT_EQ(ea.tag_normal_sigma_rad, eb.tag_normal_sigma_rad);
  EXPECT_EQ(ea.coast_after_s, eb.coast_after_s);
  EXPECT_EQ(ea.drop_after_s, eb.drop_after_s);
  const avoidance::Params &aa = a.avoidance, &ab = b.avoidance;
  EXPECT_EQ(aa.shape.radius_xy_m, ab.shape.radius_xy_m);
  EXPECT_EQ(aa.shape.half_height_m, ab.shape.half_height_m);
  EXPECT_EQ(aa.other_shape.radius_xy_m, ab.other_shape.radius_xy_m);
  EXPECT_EQ(aa.other_shape.half_height_m, ab.other_shape.half_height_m);
  EXPECT_EQ(aa.max_speed_mps, ab.max_speed_mps);
  EXPECT_EQ(aa.time_horizon_s, ab.time_horizon_s);
  EXPECT_EQ(aa.time_step_s, ab.time_step_s);
  EXPECT_EQ(aa.responsibility, ab.responsibility);
  EXPECT_EQ(aa.passing_rule, ab.passing_rule);
  EXPECT_EQ(aa.avoid_in_plane, ab.avoid_in_plane);
  EXPECT_EQ(aa.avoid_in_plane_always, ab.avoid_in_plane_always);
  EXPECT_EQ(aa.coasting_margin_sigmas, ab.coasting_margin_sigmas);
  EXPECT_EQ(aa.coasting_margin_max_m, ab.coasting_margin_max_m);
  EXPECT_EQ(aa.keep_right.bias_speed_mps, ab.keep_right.bias_speed_mps);
  EXPECT_EQ(aa.keep_right.closing_ref_mps, ab.keep_right.closing_ref_mps);
  EXPECT_EQ(aa.keep_right.target_miss, ab.keep_right.target_miss);
  EXPECT_EQ(aa.keep_right.max_bias_scale, ab.keep_right.max_bias_scale);
  EXPECT_EQ(ea.r_body_camera, eb.r_body_camera);
  ASSERT_EQ(ea.more_cameras.size(), eb.more_cameras.size());
  ASSERT_EQ(a.more_detectors.size(), b.more_detectors.size());
  for (std::size_t c = 0; c < ea.more_cameras.size(); ++c) {
    expect_same_camera(ea.more_cameras[c].camera, eb.more_cameras[c].camera);
    expect_same_camera(a.more_detectors[c].camera, b.more_detectors[c].camera);
    EXPECT_EQ(ea.more_cameras[c].t_body_camera_m, eb.more_cameras[c].t_body_camera_m);
    EXPECT_EQ(ea.more_cameras[c].r_body_camera, eb.more_cameras[c].r_body_camera);
  }
  EXPECT_EQ(a.gaze.enabled, b.gaze.enabled);
  EXPECT_EQ(a.gaze.scan_amplitude_rad, b.gaze.scan_amplitude_rad);
  EXPECT_EQ(a.gaze.scan_period_s, b.gaze.scan_period_s);
  EXPECT_EQ(a.gaze.attend_range_m, b.gaze.attend_range_m);
  EXPECT_EQ(a.gaze.max_rate_radps, b.gaze.max_rate_radps);
  EXPECT_EQ(a.gaze.attend_camera_yaw_rad, b.gaze.attend_camera_yaw_rad);
  EXPECT_EQ(a.gaze.attend_camera_hfov_rad, b.gaze.attend_camera_hfov_rad);
  EXPECT_EQ(a.gaze.blind_after_s, b.gaze.blind_after_s);
}

}  // namespace orcamesh::drone::testing
