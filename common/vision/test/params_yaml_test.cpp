#include "orcamesh/vision/params_yaml.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace orcamesh::vision {
namespace {

TEST(TagDetectorYaml, GivenAFullFileThenEveryFieldIsRead) {
  const auto root = config::Node::parse(R"(
camera: {width_px: 640, height_px: 360, fx_px: 300, fy_px: 301, cx_px: 320, cy_px: 180}
detector: {family: tag25h9, decimate: 2, quad_sigma: 0.8, threads: 2, refine_edges: false,
           decode_sharpening: 0.5, max_hamming: 1, min_decision_margin: 30, default_tag_size_m: 0.2,
           drop_unmapped_tags: true}
tags:
  - {id: 3, drone: drone2, size_m: 0.25}
  - {id: 4, drone: drone2}
)");
  const TagDetectorParams p = tag_detector_params_from_yaml(root);
  EXPECT_NO_THROW(root.reject_unknown_keys());
  EXPECT_EQ(p.family, "tag25h9");
  EXPECT_DOUBLE_EQ(p.decimate, 2.0);
  EXPECT_DOUBLE_EQ(p.quad_sigma, 0.8);
  EXPECT_EQ(p.threads, 2);
  EXPECT_FALSE(p.refine_edges);
  EXPECT_EQ(p.max_hamming, 1);
  EXPECT_DOUBLE_EQ(p.min_decision_margin, 30.0);
  EXPECT_TRUE(p.drop_unmapped_tags);
  EXPECT_DOUBLE_EQ(p.camera.fy_px, 301.0);
  EXPECT_EQ(p.tag_to_drone.at(4), "drone2");
  EXPECT_DOUBLE_EQ(p.tag_sizes_m.at(3), 0.25);
  EXPECT_EQ(p.tag_sizes_m.count(4), 0u);
}

TEST(TagDetectorYaml, GivenAFieldOfViewThenTheIntrinsicsFollow) {
  const auto root = config::Node::parse("camera: {width_px: 640, height_px: 360, hfov_deg: 92}\n");
  const TagDetectorParams p = tag_detector_params_from_yaml(root);
  EXPECT_NEAR(p.camera.fx_px, 320.0 / std::tan(46.0 * M_PI / 180.0), 1e-9);
}

TEST(TagDetectorYaml, GivenBadValuesThenTheErrorNamesTheKey) {
  auto error_of = [](const std::string& text) -> std::string {
    try {
      const auto root = config::Node::parse(text, "detector.yaml");
      tag_detector_params_from_yaml(root);
      root.reject_unknown_keys();
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  const std::string cam = "camera: {width_px: 640, height_px: 360, hfov_deg: 92}\n";
  EXPECT_NE(error_of(cam + "detector: {decimate: 0.5}\n").find("detector.decimate"), std::string::npos);
  EXPECT_NE(error_of(cam + "detector: {threads: 1.5}\n").find("detector.threads"), std::string::npos);
  EXPECT_NE(error_of(cam + "detector: {family: nope}\n").find("family"), std::string::npos);
  EXPECT_NE(error_of(cam + "detector: {decimat: 2}\n").find("decimat"), std::string::npos);
  EXPECT_NE(error_of(cam + "tags: [{id: 1, drone: a}, {id: 1, drone: b}]\n").find("tags[1].id"), std::string::npos);
  EXPECT_NE(error_of(cam + "tags: [{drone: a}]\n").find("tags[0].id"), std::string::npos);
  EXPECT_NE(error_of("camera: {width_px: 640, hfov_deg: 92}\n").find("camera.height_px"), std::string::npos);
}

}  // namespace
}  // namespace orcamesh::vision
