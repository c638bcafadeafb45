#include "orcamesh/drone/pipeline_config.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "orcamesh/avoidance/gaze.hpp"
#include "orcamesh/config/config.hpp"

namespace orcamesh::drone {
namespace {

void check(bool ok, const char* field, const char* why) {
  if (!ok) throw std::invalid_argument(std::string("PipelineConfig.") + field + ": " + why);
}

bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

}  // namespace

void PipelineConfig::validate() const {
  check(in(detector_decimate, 1.0, 8.0), "detector_decimate", "must be in [1, 8]");
  check(in(detector_quad_sigma, 0.0, 5.0), "detector_quad_sigma", "must be in [0, 5]");
  check(in(detector_min_margin, 0.0, 255.0), "detector_min_margin", "must be in [0, 255]");
  check(detector_full_frame_period >= 1 && detector_full_frame_period <= 30, "detector_full_frame_period",
        "must be an integer in [1, 30]");
  check(in(detector_blind_contrast_levels, 0.0, 255.0), "detector_blind_contrast_levels", "must be in [0, 255]");
  check(in(pixel_sigma_px, 1e-9, 100.0), "pixel_sigma_px", "must be in (0, 100]");
  check(in(distance_sigma_abs_m, 0.0, 10.0), "distance_sigma_abs_m", "must be in [0, 10]");
  check(in(distance_sigma_rel, 0.0, 1.0), "distance_sigma_rel", "must be in [0, 1]");
  check(in(other_accel_psd, 1e-9, 100.0), "other_accel_psd", "must be in (0, 100]");
  check(in(tag_normal_sigma_rad, 1e-9, 1.0), "tag_normal_sigma_rad", "must be in (0, 1]");
  check(in(camera_blind_after_s, 0.0, 60.0), "camera_blind_after_s", "must be in [0, 60]");
  check(in(coast_after_s, 1e-9, 1e4), "coast_after_s", "must be > 0");
  check(in(drop_after_s, 1e-9, 1e4) && drop_after_s > coast_after_s, "drop_after_s", "must be > coast_after_s");
  check(in(orca_shape.radius_xy_m, 1e-9, 5.0), "orca_shape.radius_xy_m", "must be in (0, 5]");
  check(in(orca_shape.half_height_m, 1e-9, 5.0), "orca_shape.half_height_m", "must be in (0, 5]");
  check(in(time_horizon_s, 1e-9, 60.0), "time_horizon_s", "must be in (0, 60]");
  check(in(max_speed_mps, 1e-9, 10.0), "max_speed_mps", "must be in (0, 10]");
  check(in(responsibility, 1e-9, 1.0), "responsibility", "must be in (0, 1]");
  check(states_on == node::StatesOn::kInputs || states_on == node::StatesOn::kFrames, "states_on",
        "must be inputs or frames");
  check(passing_rule == avoidance::PassingRule::kPlain || passing_rule == avoidance::PassingRule::kKeepRight,
        "passing_rule", "must be plain or keep_right");
  check(in(keep_right_speed_mps, 1e-9, 2.0), "keep_right_speed_mps", "must be in (0, 2]");
  check(in(keep_right_closing_ref_mps, 0.0, 10.0), "keep_right_closing_ref_mps", "must be 0 (off) or in (0, 10]");
  check(in(keep_right_max_bias_scale, 1.0, 5.0), "keep_right_max_bias_scale", "must be in [1, 5]");
  check(in(keep_right_target_miss, 1.0, avoidance::KeepRightParams{}.engage_miss), "keep_right_target_miss",
        "must be in [1, 1.5] (at most the rule's engage_miss)");
  check(in(coasting_margin_sigmas, 0.0, 10.0), "coasting_margin_sigmas", "must be in [0, 10]");
  check(in(coasting_margin_max_m, 0.0, 10.0), "coasting_margin_max_m", "must be in [0, 10]");
  check(in(active_yaw_scan_amplitude_rad, 0.0, M_PI), "active_yaw_scan_amplitude_rad", "must be in [0, pi]");
  check(in(active_yaw_scan_period_s, 1e-6, 60.0), "active_yaw_scan_period_s", "must be in (0, 60]");
  check(in(active_yaw_attend_range_m, 0.0, 100.0), "active_yaw_attend_range_m", "must be in [0, 100]");
  check(in(active_yaw_max_rate_radps, 1e-6, avoidance::kMaxYawRateCommand_radps), "active_yaw_max_rate_radps",
        "must be in (0, 6] (avoidance::kMaxYawRateCommand_radps)");
  check(in(active_yaw_blind_after_s, 0.0, 60.0), "active_yaw_blind_after_s", "must be in [0, 60]");
}

PipelineConfig pipeline_config_from_yaml(const config::Node& n) {
  PipelineConfig c;
  c.detector_decimate = n.number_in("detector_decimate", c.detector_decimate, 1.0, 8.0);
  c.detector_quad_sigma = n.number_in("detector_quad_sigma", c.detector_quad_sigma, 0.0, 5.0);
  c.detector_min_margin = n.number_in("detector_min_margin", c.detector_min_margin, 0.0, 255.0);
  c.detector_full_frame_period =
      static_cast<int>(n.integer_in("detector_full_frame_period", c.detector_full_frame_period, 1, 30));
  c.detector_blind_contrast_levels =
      n.number_in("detector_blind_contrast_levels", c.detector_blind_contrast_levels, 0.0, 255.0);
  c.pixel_sigma_px = n.number_in("pixel_sigma_px", c.pixel_sigma_px, 1e-6, 100.0);
  c.distance_sigma_abs_m = n.number_in("distance_sigma_abs_m", c.distance_sigma_abs_m, 0.0, 10.0);
  c.distance_sigma_rel = n.number_in("distance_sigma_rel", c.distance_sigma_rel, 0.0, 1.0);
  c.other_accel_psd = n.number_in("other_accel_psd", c.other_accel_psd, 1e-6, 100.0);
  c.tag_normal_placement = n.get_or<bool>("tag_normal_placement", c.tag_normal_placement);
  c.tag_normal_sigma_rad = n.number_in("tag_normal_sigma_rad", c.tag_normal_sigma_rad, 1e-6, 1.0);
  c.camera_blind_after_s = n.number_in("camera_blind_after_s", c.camera_blind_after_s, 0.0, 60.0);
  c.coast_after_s = n.number_in("coast_after_s", c.coast_after_s, 1e-3, 1e4);
  c.drop_after_s = n.number_in("drop_after_s", c.drop_after_s, 1e-3, 1e4);
  if (c.drop_after_s <= c.coast_after_s) n.fail("drop_after_s", "must be > coast_after_s");
  c.orca_shape.radius_xy_m = n.number_in("orca_radius_m", c.orca_shape.radius_xy_m, 1e-3, 5.0);
  c.orca_shape.half_height_m = n.number_in("orca_half_height_m", c.orca_shape.half_height_m, 1e-3, 5.0);
  c.time_horizon_s = n.number_in("time_horizon_s", c.time_horizon_s, 1e-3, 60.0);
  c.max_speed_mps = n.number_in("max_speed_mps", c.max_speed_mps, 1e-3, 10.0);
  c.responsibility = n.number_in("responsibility", c.responsibility, 1e-3, 1.0);
  if (n.has("states_on")) {
    const std::string on = n.get<std::string>("states_on");
    if (on != "inputs" && on != "frames") n.fail("states_on", "must be inputs or frames (got '" + on + "')");
    c.states_on = on == "frames" ? node::StatesOn::kFrames : node::StatesOn::kInputs;
  }
  if (n.has("passing_rule")) {
    const std::string rule = n.get<std::string>("passing_rule");
    const std::optional<avoidance::PassingRule> r = avoidance::passing_rule_from_string(rule);
    if (!r) n.fail("passing_rule", "must be plain or keep_right (got '" + rule + "')");
    c.passing_rule = *r;
  }
  c.keep_right_speed_mps = n.number_in("keep_right_speed_mps", c.keep_right_speed_mps, 1e-3, 2.0);
  c.keep_right_closing_ref_mps = n.number_in("keep_right_closing_ref_mps", c.keep_right_closing_ref_mps, 0.0, 10.0);
  c.keep_right_max_bias_scale = n.number_in("keep_right_max_bias_scale", c.keep_right_max_bias_scale, 1.0, 5.0);
  c.keep_right_target_miss = n.number_in("keep_right_target_miss", c.keep_right_target_miss, 1.0,
                                         avoidance::KeepRightParams{}.engage_miss);
  c.avoid_in_plane = n.get_or<bool>("avoid_in_plane", c.avoid_in_plane);
  c.avoid_in_plane_always = n.get_or<bool>("avoid_in_plane_always", c.avoid_in_plane_always);
  c.coasting_margin_sigmas = n.number_in("coasting_margin_sigmas", c.coasting_margin_sigmas, 0.0, 10.0);
  c.coasting_margin_max_m = n.number_in("coasting_margin_max_m", c.coasting_margin_max_m, 0.0, 10.0);
  c.active_yaw = n.get_or<bool>("active_yaw", c.active_yaw);
  c.active_yaw_scan_amplitude_rad =
      n.number_in("active_yaw_scan_amplitude_rad", c.active_yaw_scan_amplitude_rad, 0.0, M_PI);
  c.active_yaw_scan_period_s = n.number_in("active_yaw_scan_period_s", c.active_yaw_scan_period_s, 1e-3, 60.0);
  c.active_yaw_attend_range_m = n.number_in("active_yaw_attend_range_m", c.active_yaw_attend_range_m, 0.0, 100.0);
  c.active_yaw_max_rate_radps = n.number_in("active_yaw_max_rate_radps", c.active_yaw_max_rate_radps, 1e-3,
                                               avoidance::kMaxYawRateCommand_radps);
  c.active_yaw_blind_after_s = n.number_in("active_yaw_blind_after_s", c.active_yaw_blind_after_s, 0.0, 60.0);
  c.active_yaw_image_blindness = n.get_or<bool>("active_yaw_image_blindness", c.active_yaw_image_blindness);
  return c;
}

std::string pipeline_config_to_yaml(const PipelineConfig& c) {
  c.validate();
  YAML::Emitter out;
  auto key = [&out](const char* k, const std::string& v) { out << YAML::Key << k << YAML::Value << v; };
  auto num = [&key](const char* k, double v) { key(k, config::exact_number(v)); };
  out << YAML::BeginMap;
  num("detector_decimate", c.detector_decimate);
  num("detector_quad_sigma", c.detector_quad_sigma);
  num("detector_min_margin", c.detector_min_margin);
  key("detector_full_frame_period", std::to_string(c.detector_full_frame_period));
  num("detector_blind_contrast_levels", c.detector_blind_contrast_levels);
  num("pixel_sigma_px", c.pixel_sigma_px);
  num("distance_sigma_abs_m", c.distance_sigma_abs_m);
  num("distance_sigma_rel", c.distance_sigma_rel);
  num("other_accel_psd", c.other_accel_psd);
  key("tag_normal_placement", c.tag_normal_placement ? "true" : "false");
  num("tag_normal_sigma_rad", c.tag_normal_sigma_rad);
  num("camera_blind_after_s", c.camera_blind_after_s);
  num("coast_after_s", c.coast_after_s);
  num("drop_after_s", c.drop_after_s);
  num("orca_radius_m", c.orca_shape.radius_xy_m);
  num("orca_half_height_m", c.orca_shape.half_height_m);
  num("time_horizon_s", c.time_horizon_s);
  num("max_speed_mps", c.max_speed_mps);
  num("responsibility", c.responsibility);
  key("states_on", node::to_string(c.states_on));
  key("passing_rule", avoidance::to_string(c.passing_rule));
  num("keep_right_speed_mps", c.keep_right_speed_mps);
  num("keep_right_closing_ref_mps", c.keep_right_closing_ref_mps);
  num("keep_right_max_bias_scale", c.keep_right_max_bias_scale);
  num("keep_right_target_miss", c.keep_right_target_miss);
  key("avoid_in_plane", c.avoid_in_plane ? "true" : "false");
  key("avoid_in_plane_always", c.avoid_in_plane_always ? "true" : "false");
  num("coasting_margin_sigmas", c.coasting_margin_sigmas);
  num("coasting_margin_max_m", c.coasting_margin_max_m);
  key("active_yaw", c.active_yaw ? "true" : "false");
  num("active_yaw_scan_amplitude_rad", c.active_yaw_scan_amplitude_rad);
  num("active_yaw_scan_period_s", c.active_yaw_scan_period_s);
  num("active_yaw_attend_range_m", c.active_yaw_attend_range_m);
  num("active_yaw_max_rate_radps", c.active_yaw_max_rate_radps);
  num("active_yaw_blind_after_s", c.active_yaw_blind_after_s);
  key("active_yaw_image_blindness", c.active_yaw_image_blindness ? "true" : "false");
  out << YAML::EndMap;
  if (!out.good()) throw std::logic_error(std::string("pipeline_config_to_yaml: ") + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

}  // namespace orcamesh::drone
