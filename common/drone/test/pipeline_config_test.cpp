// The pipeline section: defaults, range checks naming the field, its reader and writer side by
// side, and what make_pipeline_params passes on to the cores.
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "orcamesh/config/config.hpp"
#include "orcamesh/drone/pipeline_config.hpp"
#include "orcamesh/drone/pipeline_params.hpp"
#include "orcamesh/world/scenario.hpp"

namespace orcamesh::drone {
namespace {

// Each one-key YAML section fails to read with a ConfigError naming that key.
void expect_each_fails_naming_its_key(std::initializer_list<const char*> sections) {
  for (const char* bad : sections) {
    try {
      pipeline_config_from_yaml(config::Node::parse(bad));
      ADD_FAILURE() << "no throw for " << bad;
    } catch (const config::ConfigError& e) {
      const std::string key = std::string(bad).substr(0, std::string(bad).find(':'));
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

// validate() of `c` throws std::invalid_argument naming `key`.
void expect_validate_names(const PipelineConfig& c, const std::string& key) {
  try {
    c.validate();
    ADD_FAILURE() << "no throw for " << key;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(PipelineConfig, DefaultsAreValidAndBadFieldsThrowNamingThem) {
  EXPECT_NO_THROW(PipelineConfig{}.validate());
  PipelineConfig c;
  c.drop_after_s = c.coast_after_s;
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("drop_after_s"), std::string::npos);
  }
  c = {};
  c.responsibility = 0.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(PipelineConfig, YamlReadsKeysAndLeavesUnknownOnesForRejection) {
  const config::Node n = config::Node::parse("detector_decimate: 2\norca_radius_m: 0.7\nbogus: 1\n");
  const PipelineConfig c = pipeline_config_from_yaml(n);
  EXPECT_DOUBLE_EQ(c.detector_decimate, 2.0);
  EXPECT_DOUBLE_EQ(c.orca_shape.radius_xy_m, 0.7);
  EXPECT_THROW(n.reject_unknown_keys(), config::ConfigError);
  EXPECT_THROW(pipeline_config_from_yaml(config::Node::parse("states_on: sideways\n")), config::ConfigError);
  EXPECT_EQ(pipeline_config_from_yaml(config::Node::parse("states_on: frames\n")).states_on, node::StatesOn::kFrames);
}

TEST(PipelineConfig, DetectorFullFramePeriodIsReadValidatedAndPassedToTheDetector) {
  EXPECT_EQ(PipelineConfig{}.detector_full_frame_period, 3);
  EXPECT_EQ(pipeline_config_from_yaml(config::Node::parse("detector_full_frame_period: 5\n")).detector_full_frame_period,
            5);
  for (const char* bad : {"detector_full_frame_period: 0\n", "detector_full_frame_period: 31\n",
                          "detector_full_frame_period: 2.5\n"}) {
    try {
      pipeline_config_from_yaml(config::Node::parse(bad));
      ADD_FAILURE() << "no throw for " << bad;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("detector_full_frame_period"), std::string::npos) << e.what();
    }
  }
  PipelineConfig c;
  c.detector_full_frame_period = 0;
  expect_validate_names(c, "detector_full_frame_period");
  c.detector_full_frame_period = 7;
  EXPECT_EQ(make_pipeline_params(world::head_on_scenario(1), 0, c).detector.full_frame_period, 7);
  c.detector_full_frame_period = 1;
  EXPECT_EQ(make_pipeline_params(world::head_on_scenario(1), 0, c).detector.full_frame_period, 1);
}

TEST(PipelineConfig, PassingRuleIsPlainByDefaultAndABadValueFailsNamingTheKey) {
  EXPECT_EQ(PipelineConfig{}.passing_rule, avoidance::PassingRule::kPlain);
  EXPECT_EQ(make_pipeline_params(world::head_on_scenario(1), 0, PipelineConfig{}).avoidance.passing_rule,
            avoidance::PassingRule::kPlain);
  const PipelineConfig kr =
      pipeline_config_from_yaml(config::Node::parse("passing_rule: keep_right\nkeep_right_speed_mps: 0.4\n"
                                                    "keep_right_closing_ref_mps: 1.4\nkeep_right_max_bias_scale: 1.8\n"
                                                    "keep_right_target_miss: 1.4\n"));
  EXPECT_EQ(kr.passing_rule, avoidance::PassingRule::kKeepRight);
  const avoidance::Params a = make_pipeline_params(world::head_on_scenario(1), 1, kr).avoidance;
  EXPECT_EQ(a.passing_rule, avoidance::PassingRule::kKeepRight);
  EXPECT_EQ(a.keep_right.bias_speed_mps, 0.4);
  EXPECT_EQ(a.keep_right.closing_ref_mps, 1.4);
  EXPECT_EQ(a.keep_right.max_bias_scale, 1.8);
  EXPECT_EQ(a.keep_right.target_miss, 1.4);
  EXPECT_EQ(PipelineConfig{}.keep_right_target_miss, avoidance::KeepRightParams{}.target_miss);
  EXPECT_EQ(PipelineConfig{}.keep_right_closing_ref_mps, avoidance::KeepRightParams{}.closing_ref_mps);
  EXPECT_EQ(pipeline_config_from_yaml(config::Node::parse("keep_right_closing_ref_mps: 0\n")).keep_right_closing_ref_mps,
            0.0) << "0 turns the growth off";
  EXPECT_EQ(pipeline_config_from_yaml(config::Node::parse("passing_rule: plain\n")).passing_rule,
            avoidance::PassingRule::kPlain);
  expect_each_fails_naming_its_key({"passing_rule: keep_left\n", "passing_rule: 1\n", "passing_rule: [plain]\n",
                                    "keep_right_speed_mps: 0\n", "keep_right_speed_mps: 2.5\n",
                                    "keep_right_closing_ref_mps: -0.1\n", "keep_right_max_bias_scale: 0.9\n",
                                    "keep_right_target_miss: 0.95\n", "keep_right_target_miss: 1.6\n"});
  PipelineConfig c;
  c.passing_rule = static_cast<avoidance::PassingRule>(7);
  expect_validate_names(c, "passing_rule");
}

TEST(PipelineConfig, CoastingMarginIsOffByDefaultReachesTheAvoidanceAndABadValueFailsNamingTheKey) {
  EXPECT_EQ(make_pipeline_params(world::head_on_scenario(1), 0, PipelineConfig{}).avoidance.coasting_margin_sigmas,
            0.0) << "the paper's fixed ellipsoid";
  const PipelineConfig m =
      pipeline_config_from_yaml(config::Node::parse("coasting_margin_sigmas: 1.5\ncoasting_margin_max_m: 0.25\n"));
  const avoidance::Params a = make_pipeline_params(world::head_on_scenario(1), 1, m).avoidance;
  EXPECT_EQ(a.coasting_margin_sigmas, 1.5);
  EXPECT_EQ(a.coasting_margin_max_m, 0.25);
  expect_each_fails_naming_its_key({"coasting_margin_sigmas: -1\n", "coasting_margin_sigmas: 11\n",
                                    "coasting_margin_sigmas: .nan\n", "coasting_margin_max_m: -0.1\n",
                                    "coasting_margin_max_m: 12\n"});
  EXPECT_FALSE(PipelineConfig{}.avoid_in_plane_always);
  EXPECT_TRUE(make_pipeline_params(world::head_on_scenario(1), 0,
                                   pipeline_config_from_yaml(config::Node::parse("avoid_in_plane_always: true\n")))
                  .avoidance.avoid_in_plane_always);
  try {
    pipeline_config_from_yaml(config::Node::parse("avoid_in_plane_always: 3\n"));
    ADD_FAILURE() << "no throw";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("avoid_in_plane_always"), std::string::npos) << e.what();
  }
  PipelineConfig c;
  c.coasting_margin_max_m = -1.0;
  expect_validate_names(c, "coasting_margin_max_m");
}

TEST(PipelineConfig, TagNormalPlacementIsOffByDefaultReachesTheEstimatorAndABadValueFailsNamingTheKey) {
  const estimation::EstimatorParams off = make_pipeline_params(world::head_on_scenario(1), 0, PipelineConfig{}).estimator;
  EXPECT_FALSE(off.tag_normal_placement) << "the paper's line-of-sight model";
  const estimation::EstimatorParams on =
      make_pipeline_params(world::head_on_scenario(1), 1,
                           pipeline_config_from_yaml(config::Node::parse(
                               "tag_normal_placement: true\ntag_normal_sigma_rad: 0.05\n")))
          .estimator;
  EXPECT_TRUE(on.tag_normal_placement);
  EXPECT_EQ(on.tag_normal_sigma_rad, 0.05);
  EXPECT_GT(on.hull_offset_m, 0.0) << "the normal moves the point by hull_offset_m";
  expect_each_fails_naming_its_key({"tag_normal_placement: 3\n", "tag_normal_placement: [true]\n",
                                    "tag_normal_sigma_rad: 0\n", "tag_normal_sigma_rad: 1.5\n",
                                    "tag_normal_sigma_rad: .nan\n"});
  PipelineConfig c;
  c.tag_normal_sigma_rad = -0.1;
  expect_validate_names(c, "tag_normal_sigma_rad");
}

TEST(PipelineConfig, CameraBlindnessKeysReachTheDetectorEstimatorAndGazeAndBadValuesFailNamingTheKey) {
  const PipelineParams defaults = make_pipeline_params(world::head_on_scenario(1), 0, PipelineConfig{});
  EXPECT_EQ(defaults.detector.blind_contrast_levels, 20.0);
  EXPECT_EQ(defaults.estimator.camera_blind_after_s, 0.5);
  EXPECT_FALSE(defaults.gaze.image_blindness) << "the gaze before it, so shipped results stand";
  const PipelineParams set = make_pipeline_params(
      world::head_on_scenario(1), 1,
      pipeline_config_from_yaml(config::Node::parse(
          "detector_blind_contrast_levels: 12\ncamera_blind_after_s: 0.25\nactive_yaw_image_blindness: true\n")));
  EXPECT_EQ(set.detector.blind_contrast_levels, 12.0);
  EXPECT_EQ(set.estimator.camera_blind_after_s, 0.25);
  EXPECT_TRUE(set.gaze.image_blindness);
  expect_each_fails_naming_its_key({"detector_blind_contrast_levels: -1\n", "detector_blind_contrast_levels: 256\n",
                                    "detector_blind_contrast_levels: .nan\n", "camera_blind_after_s: -0.1\n",
                                    "camera_blind_after_s: 61\n", "active_yaw_image_blindness: 2\n"});
  PipelineConfig c;
  c.detector_blind_contrast_levels = 300.0;
  expect_validate_names(c, "detector_blind_contrast_levels");
  c = PipelineConfig{};
  c.camera_blind_after_s = std::nan("");
  expect_validate_names(c, "camera_blind_after_s");
}

TEST(PipelineConfig, WrittenSectionReadsBackToTheSameConfig) {
  PipelineConfig c;
  c.detector_decimate = 2.0;
  c.detector_quad_sigma = 0.8;
  c.detector_min_margin = 1.0 / 3.0 * 60.0;
  c.detector_full_frame_period = 5;
  c.pixel_sigma_px = 1.7;
  c.distance_sigma_abs_m = 0.031;
  c.distance_sigma_rel = 0.07;
  c.other_accel_psd = 2.5;
  c.coast_after_s = 0.3;
  c.drop_after_s = 2.2;
  c.orca_shape = {0.55, 0.85};
  c.time_horizon_s = 2.75;
  c.max_speed_mps = 1.9;
  c.responsibility = 0.6;
  c.states_on = node::StatesOn::kFrames;
  c.passing_rule = avoidance::PassingRule::kKeepRight;
  c.keep_right_speed_mps = 0.35;
  c.keep_right_closing_ref_mps = 1.25;
  c.keep_right_max_bias_scale = 1.5;
  c.avoid_in_plane = true;
  c.coasting_margin_sigmas = 1.5;
  c.coasting_margin_max_m = 0.35;
  c.avoid_in_plane_always = true;
  c.tag_normal_placement = true;
  c.tag_normal_sigma_rad = 0.07;
  c.detector_blind_contrast_levels = 17.5;
  c.camera_blind_after_s = 0.75;
  c.active_yaw_image_blindness = true;
  const config::Node n = config::Node::parse(pipeline_config_to_yaml(c), "written");
  const PipelineConfig back = pipeline_config_from_yaml(n);
  EXPECT_NO_THROW(n.reject_unknown_keys());
  EXPECT_EQ(back.detector_decimate, c.detector_decimate);
  EXPECT_EQ(back.avoid_in_plane, true);
  EXPECT_EQ(back.coasting_margin_sigmas, c.coasting_margin_sigmas);
  EXPECT_EQ(back.avoid_in_plane_always, true);
  EXPECT_EQ(back.tag_normal_placement, true);
  EXPECT_EQ(back.tag_normal_sigma_rad, c.tag_normal_sigma_rad);
  EXPECT_EQ(back.detector_blind_contrast_levels, c.detector_blind_contrast_levels);
  EXPECT_EQ(back.camera_blind_after_s, c.camera_blind_after_s);
  EXPECT_TRUE(back.active_yaw_image_blindness);
  EXPECT_EQ(back.coasting_margin_max_m, c.coasting_margin_max_m);
  EXPECT_EQ(back.detector_quad_sigma, c.detector_quad_sigma);
  EXPECT_EQ(back.detector_min_margin, c.detector_min_margin);
  EXPECT_EQ(back.detector_full_frame_period, c.detector_full_frame_period);
  EXPECT_EQ(back.pixel_sigma_px, c.pixel_sigma_px);
  EXPECT_EQ(back.distance_sigma_abs_m, c.distance_sigma_abs_m);
  EXPECT_EQ(back.distance_sigma_rel, c.distance_sigma_rel);
  EXPECT_EQ(back.other_accel_psd, c.other_accel_psd);
  EXPECT_EQ(back.coast_after_s, c.coast_after_s);
  EXPECT_EQ(back.drop_after_s, c.drop_after_s);
  EXPECT_EQ(back.orca_shape.radius_xy_m, c.orca_shape.radius_xy_m);
  EXPECT_EQ(back.orca_shape.half_height_m, c.orca_shape.half_height_m);
  EXPECT_EQ(back.time_horizon_s, c.time_horizon_s);
  EXPECT_EQ(back.max_speed_mps, c.max_speed_mps);
  EXPECT_EQ(back.responsibility, c.responsibility);
  EXPECT_EQ(back.states_on, c.states_on);
  EXPECT_EQ(back.passing_rule, c.passing_rule);
  EXPECT_EQ(back.keep_right_speed_mps, c.keep_right_speed_mps);
  EXPECT_EQ(back.keep_right_closing_ref_mps, c.keep_right_closing_ref_mps);
  EXPECT_EQ(back.keep_right_max_bias_scale, c.keep_right_max_bias_scale);
  c.responsibility = 0.0;
  EXPECT_THROW((void)pipeline_config_to_yaml(c), std::invalid_argument);
}

}  // namespace
}  // namespace orcamesh::drone
