// The camera rig (rig.hpp) and the yaw-rate loop (yaw.hpp): a scenario without a rig flies the
// paper's forward camera; a side camera sees what the forward one cannot; yaw follows its
// rate command and the velocity loop keeps the world-frame course while the drone turns.
#include <gtest/gtest.h>

#include <cmath>

#include "orcamesh/config/config.hpp"
#include "orcamesh/world/world.hpp"
#include "quiet_world.hpp"

namespace orcamesh::world {
namespace {

Scenario two_drones(double other_y_m) {
  Scenario s = head_on_scenario(3);
  s.drones[1].start_position_m = Vec3(0.0, other_y_m, 2.0);
  s.drones[0].start_position_m = Vec3(0.0, 0.0, 2.0);
  return s;
}

TEST(Rig, WithoutARigEveryDroneCarriesTheForwardCameraOfTheCameraSection) {
  Scenario s = head_on_scenario(1);
  s.camera.hfov_deg = 80.0;
  const std::vector<RigCamera> rig = rig_of(s);
  ASSERT_EQ(rig.size(), 1u);
  EXPECT_EQ(rig[0].name, "front");
  EXPECT_EQ(rig[0].hfov_deg, 80.0);
  EXPECT_EQ(rig[0].rotation_body_camera(), geometry::rotation_body_camera());
  World w(s);
  EXPECT_EQ(w.rig().size(), 1u);
}

TEST(Rig, MountYawTurnsTheOpticalAxisToTheLeftAndPitchUp) {
  RigCamera left;
  left.yaw_deg = 90.0;
  EXPECT_LT((left.rotation_body_camera() * Vec3::UnitZ() - Vec3::UnitY()).norm(), 1e-12);
  RigCamera up;
  up.pitch_deg = 30.0;
  const Vec3 axis = up.rotation_body_camera() * Vec3::UnitZ();
  EXPECT_NEAR(axis.z(), std::sin(M_PI / 6.0), 1e-12);
  EXPECT_NEAR(axis.x(), std::cos(M_PI / 6.0), 1e-12);
}

TEST(Rig, ALeftCameraSeesTheDroneBesideItThatTheForwardCameraCannot) {
  Scenario s = two_drones(2.0);  // drone2 2 m to the left of drone1 (yaw 0)
  RigCamera front = forward_camera(s.camera);
  RigCamera left = front;
  left.name = "left";
  left.yaw_deg = 90.0;
  left.position_body_m = Vec3(0.0, 0.16, 0.0);
  s.rig = {front, left};
  World w(s);
  const Renderer& r = w.renderer(1);
  const ProjectedTag seen_left = r.project_tag(w.camera_pose_of(0, 1), w.truth()[1].p_world_m,
                                               w.truth()[1].q_world_body, Face::left, 0.2);
  const ProjectedTag seen_front = r.project_tag(w.camera_pose_of(0, 0), w.truth()[1].p_world_m,
                                                w.truth()[1].q_world_body, Face::left, 0.2);
  EXPECT_TRUE(seen_left.in_front);
  EXPECT_NEAR(seen_left.centre_px[0], w.camera_intrinsics(1).cx_px, 2.0);
  EXPECT_FALSE(seen_front.in_front);
  // Rendered: the side image has drone2 in it, the forward image is background only.
  cv::Mat img_front, img_left;
  w.render_camera(0, 0, img_front);
  w.render_camera(0, 1, img_left);
  cv::Mat blank;
  std::mt19937_64 rng(1);
  Renderer(s.camera, s.body, {0}, 1).render(w.camera_pose_of(0, 0), {}, rng, blank);
  EXPECT_LT(cv::norm(img_front, blank, cv::NORM_INF), 10.0);  // noise only
  EXPECT_GT(cv::norm(img_left, blank, cv::NORM_INF), 60.0);   // a tag's black and white
}

TEST(Rig, EveryCameraTicksAtItsOwnRate) {
  Scenario s = head_on_scenario(1);
  RigCamera slow = forward_camera(s.camera);
  slow.name = "slow";
  slow.rate_hz = 10.0;
  s.rig = {forward_camera(s.camera), slow};
  World w(s);
  int frames[2] = {0, 0};
  for (int k = 0; k < 600; ++k) {
    w.step(1.0 / 600.0);
    for (std::size_t c = 0; c < 2; ++c) frames[c] += w.camera_due(0, c) ? 1 : 0;
  }
  EXPECT_EQ(frames[0], 30);
  EXPECT_EQ(frames[1], 10);
  cv::Mat img;
  EXPECT_THROW(w.render_camera(0, 2, img), std::out_of_range);
}

TEST(Rig, ReadFromTheScenarioFileWithTheCameraSectionAsDefaultsAndWrittenBackExactly) {
  const Scenario s = parse_scenario(R"(
camera: {hfov_deg: 80, rate_hz: 25}
rig:
  - {name: front}
  - {name: left, yaw_deg: 90, position_body_m: [0, 0.16, 0], width_px: 320, height_px: 180}
drones:
  - {name: drone1}
)");
  ASSERT_EQ(s.rig.size(), 2u);
  EXPECT_EQ(s.rig[0].hfov_deg, 80.0);
  EXPECT_EQ(s.rig[1].rate_hz, 25.0);
  EXPECT_EQ(s.rig[1].width_px, 320);
  EXPECT_EQ(s.rig[1].yaw_deg, 90.0);
  const Scenario back = parse_scenario(scenario_to_yaml(s));
  ASSERT_EQ(back.rig.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(back.rig[c].name, s.rig[c].name);
    EXPECT_EQ(back.rig[c].yaw_deg, s.rig[c].yaw_deg);
    EXPECT_EQ(back.rig[c].width_px, s.rig[c].width_px);
    EXPECT_EQ(back.rig[c].position_body_m, s.rig[c].position_body_m);
  }
}

TEST(Rig, ABadRigFailsNamingTheKey) {
  auto error_of = [](const std::string& rig) {
    try {
      parse_scenario("rig:\n" + rig + "\ndrones:\n  - {name: drone1}\n");
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("  - {name: front, yaw_deg: 200}").find("rig[0].yaw_deg"), std::string::npos);
  EXPECT_NE(error_of("  - {name: front, zoom: 2}").find("zoom"), std::string::npos);
  EXPECT_NE(error_of("  - {name: front}\n  - {name: front}").find("duplicate camera name"), std::string::npos);
  EXPECT_NE(error_of("  - {name: Front}").find("name"), std::string::npos);
  EXPECT_NE(error_of("  - {yaw_deg: 10}").find("name"), std::string::npos);
}

using testing::quiet_single;

TEST(Yaw, WithoutYawRateCommandsTheYawIsHeldExactly) {
  World w(quiet_single());
  for (int k = 0; k < 600; ++k) {
    w.set_command(0, w.time(), Vec3(0.5, 0.2, 0.0));
    w.step(1.0 / 600.0);
  }
  EXPECT_EQ(w.truth()[0].yaw_rad, 0.0);
  EXPECT_EQ(w.truth()[0].omega_body_radps.z(), 0.0);
}

TEST(Yaw, TheYawFollowsARateCommandWithAFirstOrderLagAndStopsWhenItIsStale) {
  World w(quiet_single());
  const double r = 0.5, tau = w.scenario().yaw.time_constant_s;
  for (int k = 0; k < 600; ++k) {  // 1 s of commands
    ASSERT_EQ(w.set_yaw_rate_command(0, w.time(), r), CommandOutcome::accepted);
    w.step(1.0 / 600.0);
  }
  // Integral of r (1 - e^{-t/tau}) over the 1 s less the actuation delay (the first command
  // acts at its stamp + actuation_delay_s); the discrete loop within a step's worth.
  const double t = 1.0 - w.scenario().dynamics.actuation_delay_s;
  const double expected = r * (t - tau * (1.0 - std::exp(-t / tau)));
  EXPECT_NEAR(w.truth()[0].yaw_rad, expected, r / 600.0 * 2.0);
  EXPECT_NEAR(w.truth()[0].omega_body_radps.z(), r, 1e-3);
  w.step(2.0);  // the last command goes stale after command_timeout_s: the turn stops
  const double yaw = w.truth()[0].yaw_rad;
  w.step(1.0);
  EXPECT_NEAR(w.truth()[0].yaw_rad, yaw, 1e-6);
  const Quat q = w.truth()[0].q_world_body;
  EXPECT_NEAR(std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z())),
              w.truth()[0].yaw_rad, 1e-9);
}

TEST(Yaw, RatesBeyondTheLimitAreClampedAndBadCommandsAreCountedAndDropped) {
  World w(quiet_single());
  for (int k = 0; k < 1200; ++k) {
    w.set_yaw_rate_command(0, w.time(), 10.0);
    w.step(1.0 / 600.0);
  }
  EXPECT_NEAR(w.truth()[0].omega_body_radps.z(), w.scenario().yaw.max_rate_radps, 1e-6);
  EXPECT_EQ(w.set_yaw_rate_command(0, w.time(), std::nan("")), CommandOutcome::rejected_non_finite);
  EXPECT_EQ(w.set_yaw_rate_command(0, w.time() + 10.0, 0.1), CommandOutcome::rejected_future_stamp);
  EXPECT_EQ(w.set_yaw_rate_command(5, w.time(), 0.1), CommandOutcome::rejected_bad_index);
  EXPECT_EQ(w.rejected_yaw_rate_commands(), 3u);
  EXPECT_EQ(w.rejected_commands(), 0u);
}

TEST(Yaw, TheDroneKeepsItsWorldFrameCourseWhileItTurns) {
  World w(quiet_single());
  double max_vy = 0.0;
  for (int k = 0; k < 600 * 8; ++k) {
    w.set_command(0, w.time(), Vec3(0.7, 0.0, 0.0));
    w.set_yaw_rate_command(0, w.time(), 0.8);  // more than a full turn
    w.step(1.0 / 600.0);
    if (w.time() > 3.0) max_vy = std::max(max_vy, std::abs(w.truth()[0].v_world_mps.y()));
  }
  EXPECT_NEAR(w.truth()[0].v_world_mps.x(), 0.7, 0.05);
  EXPECT_LT(max_vy, 0.05);
  EXPECT_GT(std::abs(w.truth()[0].yaw_rad), 0.0);
}

}  // namespace
}  // namespace orcamesh::world
