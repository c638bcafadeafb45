#include "orcamesh/estimation/params_yaml.hpp"

#include <gtest/gtest.h>

namespace orcamesh::estimation {
namespace {

TEST(EstimatorYaml, GivenAFileThenTheFieldsAreReadAndOthersKeepTheirDefaults) {
  const auto root = config::Node::parse(R"(
own_drone: drone3
camera: {width_px: 640, height_px: 360, hfov_deg: 92}
estimator: {t_body_camera_m: [0.2, 0, 0.05], other_accel_psd: 0.3, hull_offset_m: 0.125, max_tracks: 4,
            assume_hover_without_command: false}
)");
  const EstimatorParams p = estimator_params_from_yaml(root);
  EXPECT_NO_THROW(root.reject_unknown_keys());
  EXPECT_EQ(p.own_drone, "drone3");
  EXPECT_DOUBLE_EQ(p.t_body_camera_m.z(), 0.05);
  EXPECT_DOUBLE_EQ(p.other_accel_psd, 0.3);
  EXPECT_DOUBLE_EQ(p.hull_offset_m, 0.125);
  EXPECT_EQ(p.max_tracks, 4);
  EXPECT_FALSE(p.assume_hover_without_command);
  EXPECT_DOUBLE_EQ(p.pixel_sigma_px, EstimatorParams{}.pixel_sigma_px);
}

TEST(EstimatorYaml, GivenBadValuesThenTheErrorNamesTheKey) {
  auto error_of = [](const std::string& text) -> std::string {
    try {
      const auto root = config::Node::parse(text, "estimator.yaml");
      estimator_params_from_yaml(root);
      root.reject_unknown_keys();
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  const std::string head = "own_drone: drone1\ncamera: {width_px: 640, height_px: 360, hfov_deg: 92}\n";
  EXPECT_NE(error_of("camera: {width_px: 640, height_px: 360, hfov_deg: 92}\n").find("own_drone"), std::string::npos);
  EXPECT_NE(error_of(head + "estimator: {pixel_sigma_px: -1}\n").find("estimator.pixel_sigma_px"), std::string::npos);
  EXPECT_NE(error_of(head + "estimator: {t_body_camera_m: [1, 2]}\n").find("t_body_camera_m"), std::string::npos);
  EXPECT_NE(error_of(head + "estimator: {coast_after_s: 2, drop_after_s: 1}\n").find("drop_after_s"), std::string::npos);
  EXPECT_NE(error_of(head + "estimator: {gate: 3}\n").find("estimator.gate"), std::string::npos);
}

}  // namespace
}  // namespace orcamesh::estimation
