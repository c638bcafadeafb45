// The rig and active yaw in a drone's parameters: every camera of the scenario's rig gets a
// detector and an estimator mount, the default stays the single forward camera, and the
// active_yaw keys reach the avoidance node's gaze, named when bad.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "orcamesh/config/config.hpp"
#include "orcamesh/drone/drone_setup.hpp"
#include "orcamesh/drone/node_params.hpp"
#include "orcamesh/drone/pipeline_params.hpp"
#include "orcamesh/world/rig.hpp"
#include "orcamesh/world/scenario.hpp"

namespace orcamesh::drone {
namespace {

world::Scenario with_side_cameras() {
  world::Scenario s = world::head_on_scenario(1);
  world::RigCamera front = world::forward_camera(s.camera);
  world::RigCamera left = front, right = front;
  left.name = "left";
  left.yaw_deg = 90.0;
  left.width_px = 320;
  left.height_px = 180;
  left.hfov_deg = 80.0;
  left.position_body_m = world::Vec3(0.0, 0.16, 0.0);
  right.name = "right";
  right.yaw_deg = -90.0;
  s.rig = {front, left, right};
  return s;
}

TEST(RigParams, TheDefaultRigIsTheForwardCameraAlone) {
  const PipelineParams p = make_pipeline_params(world::head_on_scenario(1), 0, PipelineConfig{});
  EXPECT_TRUE(p.more_detectors.empty());
  EXPECT_TRUE(p.estimator.more_cameras.empty());
  EXPECT_EQ(p.estimator.r_body_camera, geometry::rotation_body_camera());
  EXPECT_FALSE(p.gaze.enabled);
  const NodeParams n = make_node_params(p, node::StatesOn::kInputs, 30.0);
  ASSERT_EQ(n.detectors().size(), 1u);
  EXPECT_EQ(n.detectors()[0].camera, 0);
  EXPECT_FALSE(n.avoidance.gaze.enabled);
}

TEST(RigParams, EveryCameraOfTheRigGetsADetectorAndAMountWithItsIntrinsics) {
  const PipelineParams p = make_pipeline_params(with_side_cameras(), 1, PipelineConfig{});
  ASSERT_EQ(p.more_detectors.size(), 2u);
  ASSERT_EQ(p.estimator.more_cameras.size(), 2u);
  EXPECT_EQ(p.more_detectors[0].camera.width_px, 320);
  EXPECT_EQ(p.estimator.more_cameras[0].camera.width_px, 320);
  EXPECT_EQ(p.estimator.more_cameras[0].t_body_camera_m, world::Vec3(0.0, 0.16, 0.0));
  EXPECT_LT((p.estimator.more_cameras[1].r_body_camera * world::Vec3::UnitZ() + world::Vec3::UnitY()).norm(), 1e-12);
  EXPECT_EQ(p.more_detectors[1].tag_to_drone, p.detector.tag_to_drone);
  const NodeParams n = make_node_params(p, node::StatesOn::kInputs, 30.0);
  ASSERT_EQ(n.detectors().size(), 3u);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(n.detectors()[static_cast<std::size_t>(c)].camera, c);
  EXPECT_EQ(p.gaze.attend_camera_yaw_rad, (std::vector<double>{0.0, M_PI / 2.0, -M_PI / 2.0}));
  const double front_hfov_rad = world::head_on_scenario(1).camera.hfov_deg * M_PI / 180.0;
  EXPECT_EQ(p.gaze.attend_camera_hfov_rad, (std::vector<double>{front_hfov_rad, 80.0 * M_PI / 180.0, front_hfov_rad}));
}

TEST(RigParams, ActiveYawKeysReachTheGazeAndBadOnesAreNamed) {
  const config::Node n =
      config::Node::parse("active_yaw: true\nactive_yaw_scan_amplitude_rad: 0.8\nactive_yaw_max_rate_radps: 1.5\n"
                          "active_yaw_blind_after_s: 2.5\n");
  const PipelineConfig c = pipeline_config_from_yaml(n);
  const NodeParams np = make_node_params(make_pipeline_params(world::head_on_scenario(1), 0, c),
                                         node::StatesOn::kInputs, 30.0);
  EXPECT_TRUE(np.avoidance.gaze.enabled);
  EXPECT_EQ(np.avoidance.gaze.scan_amplitude_rad, 0.8);
  EXPECT_EQ(np.avoidance.gaze.max_rate_radps, 1.5);
  EXPECT_EQ(np.avoidance.gaze.blind_after_s, 2.5);
  try {
    pipeline_config_from_yaml(config::Node::parse("active_yaw_blind_after_s: -1\n"));
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("active_yaw_blind_after_s"), std::string::npos) << e.what();
  }
  try {
    pipeline_config_from_yaml(config::Node::parse("active_yaw_scan_period_s: 0\n"));
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("active_yaw_scan_period_s"), std::string::npos) << e.what();
  }
  EXPECT_THROW(pipeline_config_from_yaml(config::Node::parse("active_yaw: sometimes\n")), config::ConfigError);
}

TEST(RigParams, AScenarioFileWithARigAndActiveYawIsWrittenAndReadBackToTheSameParams) {
  PipelineConfig c;
  c.active_yaw = true;
  c.active_yaw_attend_range_m = 4.5;
  const world::Scenario s = with_side_cameras();
  const DroneSetup back = drone_setup_from_yaml(config::Node::parse(scenario_file_yaml(s, c)), "drone2");
  EXPECT_EQ(back.pipeline.active_yaw, true);
  EXPECT_EQ(back.pipeline.active_yaw_attend_range_m, 4.5);
  ASSERT_EQ(back.scenario.rig.size(), 3u);
  EXPECT_EQ(back.params.estimator.more_cameras.size(), 2u);
  EXPECT_EQ(back.params.gaze.attend_camera_yaw_rad.size(), 3u);
}

}  // namespace
}  // namespace orcamesh::drone
