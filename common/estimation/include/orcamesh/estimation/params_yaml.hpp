#pragma once
// Reading the estimator's parameters from YAML (strict: orcamesh::config; every error names the
// key). The caller runs reject_unknown_keys() on the whole file afterwards.
//
//   own_drone: drone1            # required unless set in `defaults`
//   camera: {...}                # as vision::camera_from_yaml; optional when in `defaults`
//   estimator:                   # every key optional; names and ranges as EstimatorParams
//     t_body_camera_m: [0.2, 0.0, 0.0]
//     velocity_gain_per_s: 2.0
//     own_accel_psd: 0.5
//     other_accel_psd: 1.0
//     assume_hover_without_command: true
//     command_timeout_s: 0.5
//     odometry_velocity_sigma_mps: 0.1
//     pixel_sigma_px: 2.0
//     distance_sigma_abs_m: 0.05
//     distance_sigma_rel: 0.05
//     hull_offset_m: 0.0
//     initial_own_velocity_sigma_mps: 1.0
//     initial_other_velocity_sigma_mps: 1.5
//     gate_chi2_detection: 16.27
//     gate_chi2_odometry: 16.27
//     reinit_after_rejections: 5
//     coast_after_s: 0.2
//     drop_after_s: 3.0
//     max_sample_lag_s: 0.1
//     max_time_jump_s: 10.0
//     attitude_buffer_s: 1.0
//     max_tracks: 16

#include "orcamesh/config/config.hpp"
#include "orcamesh/estimation/relative_estimator.hpp"

namespace orcamesh::estimation {

/// Throws config::ConfigError naming the key, also for values EstimatorParams::validate() refuses.
EstimatorParams estimator_params_from_yaml(const config::Node& root, EstimatorParams defaults = {});

}  // namespace orcamesh::estimation
