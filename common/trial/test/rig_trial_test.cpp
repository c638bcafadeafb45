// The camera rig and active yaw end to end in process (world renderer per camera, a detector
// node per camera, the estimator with each camera's mount, the avoidance's gaze turning the
// drone): a drone hovering beside another never sees it with the paper's forward camera, sees
// it with a side camera, and finds it with the forward camera alone once it may turn its yaw;
// the detector judges the simulator's back-lit cameras blind, its lit ones never.
#include <gtest/gtest.h>

#include "orcamesh/drone/pipeline_params.hpp"
#include "orcamesh/trial/runner.hpp"
#include "orcamesh/vision/tag_detector.hpp"
#include "orcamesh/world/world.hpp"
#include "orcamesh/world/rig.hpp"
#include "orcamesh/world/scenario.hpp"

namespace orcamesh::trial {
namespace {

// drone1 at the origin facing +x, drone2 hovering 3 m to its left; nobody flies.
world::Scenario side_by_side() {
  world::Scenario s = world::head_on_scenario(5);
  s.drones[0].start_position_m = world::Vec3(0.0, 0.0, 2.0);
  s.drones[1].start_position_m = world::Vec3(0.0, 3.0, 2.0);
  for (world::DroneSpec& d : s.drones) d.pilot.type = world::PilotSpec::Type::stationary;
  s.duration_s = 5.0;
  return s;
}

// drone1's estimates of drone2 that a detection updated.
std::vector<scoring::RelativeEstimate> measured(const TrialResult& r) {
  std::vector<scoring::RelativeEstimate> out;
  for (const auto& e : r.record.drones[0].estimates) {
    if (e.target == "drone2" && e.measured) out.push_back(e);
  }
  return out;
}

TEST(RigTrial, ThePapersForwardCameraNeverSeesTheDroneBesideIt) {
  const TrialResult r = run_trial(side_by_side(), TrialOptions{});
  EXPECT_TRUE(measured(r).empty());
  EXPECT_GT(r.stats.frames, 0u);
}

TEST(RigTrial, ASideCameraSeesItAndTheEstimatorPlacesItWithThatCamerasMount) {
  world::Scenario s = side_by_side();
  world::RigCamera front = world::forward_camera(s.camera), left = front;
  left.name = "left";
  left.yaw_deg = 90.0;
  left.position_body_m = world::Vec3(0.0, 0.16, 0.0);
  s.rig = {front, left};
  const TrialResult single = run_trial(side_by_side(), TrialOptions{});
  const TrialResult r = run_trial(s, TrialOptions{});
  EXPECT_EQ(r.stats.frames, 2 * single.stats.frames);  // every camera's frames, both drones
  const std::vector<scoring::RelativeEstimate> m = measured(r);
  ASSERT_GT(m.size(), 30u);
  // True p_rel is (0, 3, 0) up to the drones' drift while hovering.
  EXPECT_NEAR(m.back().p_rel_m.x(), 0.0, 0.3);
  EXPECT_NEAR(m.back().p_rel_m.y(), 3.0, 0.3);
  EXPECT_NEAR(m.back().p_rel_m.z(), 0.0, 0.3);
}

TEST(RigTrial, WithActiveYawTheForwardCameraAloneFindsItByTurning) {
  TrialOptions o;
  o.pipeline.active_yaw = true;
  const TrialResult r = run_trial(side_by_side(), o);
  const std::vector<scoring::RelativeEstimate> m = measured(r);
  ASSERT_GT(m.size(), 10u);
  EXPECT_NEAR(m.back().p_rel_m.y(), 3.0, 0.4);
  EXPECT_EQ(r.world_collisions.size(), 0u);
}

// The simulator's back-lit cameras (veiling glare, world.cpp) against the detector a drone gets
// from its scenario: over 3 s of a drone in view every frame of a back-lit camera that holds no tag is
// judged blind, and no frame of a lit camera ever is, tag in view or not.
TEST(RigTrial, TheDetectorJudgesTheSimulatorsBackLitCamerasBlindAndItsLitOnesNever) {
  for (const double glare : {0.85, 0.97}) {
    // drone2 hovers 2.5 m ahead of drone1 (nobody flies: the world alone, no pilot).
    world::Scenario lit = world::head_on_scenario(3);
    lit.drones[0].start_position_m = world::Vec3(-1.25, 0.0, 2.0);
    lit.drones[1].start_position_m = world::Vec3(1.25, 0.0, 2.0);
    world::Scenario s = lit;
    s.camera.backlit_probability = 1.0;
    s.camera.backlit_glare_min = glare;
    s.camera.backlit_glare_max = glare;
    for (world::Scenario* scenario : {&s, &lit}) {
      const bool backlit = scenario == &s;
      world::World w(*scenario);
      vision::TagDetector detector(drone::make_pipeline_params(*scenario, 0, drone::PipelineConfig{}).detector);
      int frames = 0, blind = 0, seen = 0;
      cv::Mat image;
      for (int k = 0; k < 90; ++k) {  // 3 s at 30 Hz
        w.step(1.0 / 30.0);
        w.render_camera(0, image);
        const vision::DetectionFrame f = detector.detect(image, w.time());
        ++frames;
        blind += f.camera_blind ? 1 : 0;
        seen += f.detections.empty() ? 0 : 1;
        if (backlit) {
          EXPECT_EQ(f.camera_blind, f.detections.empty()) << "glare " << glare << " frame " << k;
        } else {
          EXPECT_FALSE(f.camera_blind) << "frame " << k << " contrast " << f.image_contrast;
        }
      }
      if (backlit) {
        EXPECT_GT(blind, frames / 2) << "glare " << glare;
      } else {
        EXPECT_GT(seen, frames / 2) << "the lit camera sees the other drone";
      }
    }
  }
}

}  // namespace
}  // namespace orcamesh::trial
