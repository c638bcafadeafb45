#include "orcamesh/estimation/params_yaml.hpp"

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "orcamesh/vision/params_yaml.hpp"

namespace orcamesh::estimation {
namespace {
// An integer-valued number in [lo, hi]; 1.5 for a count is an error, not a truncation.
int integer_in(const config::Node& n, std::string_view key, int fallback, int lo, int hi) {
  const double v = n.number_in(key, fallback, lo, hi);
  if (v != static_cast<double>(static_cast<int>(v))) n.fail(key, "must be an integer");
  return static_cast<int>(v);
}
}  // namespace

EstimatorParams estimator_params_from_yaml(const config::Node& root, EstimatorParams p) {
  if (root.has("own_drone") || p.own_drone.empty()) p.own_drone = root.get<std::string>("own_drone");
  if (const auto cam = root.optional_child("camera")) p.camera = vision::camera_from_yaml(*cam);
  if (const auto e = root.optional_child("estimator")) {
    if (e->has("t_body_camera_m")) {
      const auto v = e->get<std::vector<double>>("t_body_camera_m");
      if (v.size() != 3) e->fail("t_body_camera_m", "must be a list of 3 numbers");
      p.t_body_camera_m = Vec3(v[0], v[1], v[2]);
    }
    p.velocity_gain_per_s = e->number_in("velocity_gain_per_s", p.velocity_gain_per_s, 1e-6, 100.0);
    p.own_accel_psd = e->number_in("own_accel_psd", p.own_accel_psd, 1e-9, 100.0);
    p.other_accel_psd = e->number_in("other_accel_psd", p.other_accel_psd, 1e-9, 100.0);
    p.assume_hover_without_command = e->get_or<bool>("assume_hover_without_command", p.assume_hover_without_command);
    p.command_timeout_s = e->number_in("command_timeout_s", p.command_timeout_s, 1e-6, 10.0);
    p.odometry_velocity_sigma_mps = e->number_in("odometry_velocity_sigma_mps", p.odometry_velocity_sigma_mps, 1e-9, 10.0);
    p.pixel_sigma_px = e->number_in("pixel_sigma_px", p.pixel_sigma_px, 1e-9, 100.0);
    p.distance_sigma_abs_m = e->number_in("distance_sigma_abs_m", p.distance_sigma_abs_m, 0.0, 10.0);
    p.distance_sigma_rel = e->number_in("distance_sigma_rel", p.distance_sigma_rel, 0.0, 1.0);
    p.hull_offset_m = e->number_in("hull_offset_m", p.hull_offset_m, 0.0, 2.0);
    p.initial_own_velocity_sigma_mps =
        e->number_in("initial_own_velocity_sigma_mps", p.initial_own_velocity_sigma_mps, 1e-9, 100.0);
    p.initial_other_velocity_sigma_mps =
        e->number_in("initial_other_velocity_sigma_mps", p.initial_other_velocity_sigma_mps, 1e-9, 100.0);
    p.gate_chi2_detection = e->number_in("gate_chi2_detection", p.gate_chi2_detection, 1e-9, 1e9);
    p.gate_chi2_odometry = e->number_in("gate_chi2_odometry", p.gate_chi2_odometry, 1e-9, 1e9);
    p.reinit_after_rejections = integer_in(*e, "reinit_after_rejections", p.reinit_after_rejections, 1, 1000000);
    p.coast_after_s = e->number_in("coast_after_s", p.coast_after_s, 1e-9, 1e6);
    p.drop_after_s = e->number_in("drop_after_s", p.drop_after_s, 1e-9, 1e6);
    p.max_sample_lag_s = e->number_in("max_sample_lag_s", p.max_sample_lag_s, 0.0, 5.0);
    p.max_time_jump_s = e->number_in("max_time_jump_s", p.max_time_jump_s, 1e-9, 1e9);
    p.attitude_buffer_s = e->number_in("attitude_buffer_s", p.attitude_buffer_s, 0.0, 1e3);
    p.max_tracks = integer_in(*e, "max_tracks", p.max_tracks, 1, 64);
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& ex) {
    root.fail("estimator", ex.what());
  }
  return p;
}

}  // namespace orcamesh::estimation
