// Active perception (gaze.hpp): the scan about the course, attending the nearest track
// (coasting first) with the camera that needs the least turn, blind cameras passed over (by
// lost tracks, or by their images),
// limits and bad input.
#include "orcamesh/avoidance/gaze.hpp"

#include <cmath>
#include <tuple>
#include <utility>

#include <gtest/gtest.h>

namespace orcamesh::avoidance {
namespace {

GazeParams on() {
  GazeParams p;
  p.enabled = true;
  return p;
}

RelativeTrack track(const char* name, const Vec3& p_rel, bool coasting) {
  RelativeTrack t;
  t.drone = name;
  t.p_rel_world_m = p_rel;
  t.coasting = coasting;
  return t;
}

TEST(Gaze, DisabledItNeverCommandsAYawRate) {
  Gaze g(GazeParams{});
  RelativeStates s;
  s.tracks.push_back(track("drone2", Vec3(0.0, 2.0, 0.0), true));
  const GazeDecision d = g.decide(1.0, 0.0, Vec3(0.7, 0.0, 0.0), s);
  EXPECT_EQ(d.mode, GazeMode::kOff);
  EXPECT_EQ(d.yaw_rate_radps, 0.0);
}

TEST(Gaze, WithNoTrackItSweepsTheCourseByTheAmplitudeEachWay) {
  Gaze g(on());
  const GazeParams& p = g.params();
  double lo = 10.0, hi = -10.0;
  for (int k = 0; k <= 400; ++k) {
    const GazeDecision d = g.decide(k * p.scan_period_s / 400.0, 0.0, Vec3(0.0, 0.7, 0.0), {});  // course +y
    EXPECT_EQ(d.mode, GazeMode::kScan);
    lo = std::min(lo, d.target_yaw_rad);
    hi = std::max(hi, d.target_yaw_rad);
  }
  EXPECT_NEAR(lo, M_PI / 2.0 - p.scan_amplitude_rad, 1e-9);
  EXPECT_NEAR(hi, M_PI / 2.0 + p.scan_amplitude_rad, 1e-9);
}

TEST(Gaze, TheHeadingItCommandsReachesTheSweepsAmplitudeEachWay) {
  // A drone that turns exactly at the commanded rate, deciding at 30 Hz for two sweeps: the
  // sweep's rate is fed forward, so the heading does not trail the target by rate / gain.
  Gaze g(on());
  const GazeParams& p = g.params();
  double yaw = 0.0, lo = 0.0, hi = 0.0;
  const double dt = 1.0 / 30.0;
  for (int k = 0; k * dt < 2.0 * p.scan_period_s; ++k) {
    yaw += g.decide(k * dt, yaw, Vec3(0.7, 0.0, 0.0), {}).yaw_rate_radps * dt;
    lo = std::min(lo, yaw);
    hi = std::max(hi, yaw);
  }
  EXPECT_GT(hi, 0.9 * p.scan_amplitude_rad);
  EXPECT_LT(lo, -0.9 * p.scan_amplitude_rad);
  EXPECT_LT(hi, 1.1 * p.scan_amplitude_rad);
}

TEST(Gaze, TheSweepStartsAtItsFirstDecisionSoAnyClockGivesTheSameSweep) {
  // The mesh decides on wall time (~1.7e9 s), the in-process runner on world time (from 0).
  Gaze wall(on()), world(on());
  for (int k = 0; k <= 400; ++k) {
    const double t = k * 0.01;
    const GazeDecision a = wall.decide(1.7e9 + t, 0.0, Vec3(0.7, 0.0, 0.0), {});
    const GazeDecision b = world.decide(t, 0.0, Vec3(0.7, 0.0, 0.0), {});
    EXPECT_NEAR(a.target_yaw_rad, b.target_yaw_rad, 1e-5) << t;
  }
  EXPECT_EQ(Gaze(on()).decide(1.7e9, 0.0, Vec3(0.7, 0.0, 0.0), {}).target_yaw_rad, 0.0);  // phase 0: the course
}

TEST(Gaze, ItAttendsTheNearestCoastingTrackBeforeANearerTrackedOne) {
  Gaze g(on());
  RelativeStates s;
  s.tracks.push_back(track("near_tracked", Vec3(1.0, 0.0, 0.0), false));
  s.tracks.push_back(track("coasting", Vec3(0.0, -3.0, 0.0), true));
  s.tracks.push_back(track("far_coasting", Vec3(-20.0, 0.0, 0.0), true));  // beyond attend_range_m
  const GazeDecision d = g.decide(0.0, 0.0, Vec3(0.7, 0.0, 0.0), s);
  EXPECT_EQ(d.mode, GazeMode::kAttend);
  EXPECT_NEAR(d.target_yaw_rad, -M_PI / 2.0, 1e-12);
  EXPECT_EQ(d.yaw_rate_radps, -g.params().max_rate_radps);  // 2/s * 1.57 rad, clamped to 1 rad/s
  s.tracks[1].coasting = false;  // both tracked: the nearer
  EXPECT_NEAR(g.decide(0.0, 0.0, Vec3(0.7, 0.0, 0.0), s).target_yaw_rad, 0.0, 1e-12);
}

TEST(Gaze, ItCentresTheTrackInTheCameraThatNeedsTheLeastTurn) {
  GazeParams p = on();
  p.attend_camera_yaw_rad = {0.0, M_PI / 2.0, -M_PI / 2.0};  // front, left, right
  p.attend_camera_hfov_rad = {1.6, 1.6, 1.6};
  Gaze g(p);
  RelativeStates s;
  s.tracks.push_back(track("drone2", Vec3(-0.5, 2.0, 0.0), true));  // bearing ~104 deg: left camera
  const GazeDecision d = g.decide(0.0, 0.0, Vec3(0.7, 0.0, 0.0), s);
  EXPECT_NEAR(d.target_yaw_rad, std::atan2(2.0, -0.5) - M_PI / 2.0, 1e-12);
  EXPECT_NEAR(d.yaw_rate_radps, p.gain_per_s * d.target_yaw_rad, 1e-12);
}

TEST(Gaze, ACameraWithALostTrackInViewAndNoneSeenIsPassedOverAfterBlindAfterS) {
  GazeParams p = on();
  p.attend_camera_yaw_rad = {0.0, M_PI / 2.0, -M_PI / 2.0};  // front, left, right
  p.attend_camera_hfov_rad = {1.6, 1.6, 1.6};
  p.blind_after_s = 1.0;
  Gaze g(p);
  RelativeStates s;
  s.tracks.push_back(track("drone2", Vec3(0.0, 2.0, 0.0), true));  // bearing 90 deg: the left camera's centre
  const double dt = 1.0 / 30.0;
  // The heading stays 0, so the lost track sits in the left camera's view, decision after decision.
  int k = 0;
  for (; k * dt < 0.9; ++k) {
    EXPECT_NEAR(g.decide(k * dt, 0.0, Vec3(0.7, 0.0, 0.0), s).target_yaw_rad, 0.0, 1e-12) << "left camera, no turn";
  }
  EXPECT_FALSE(g.camera_blind(1));
  for (; k * dt < 1.1; ++k) g.decide(k * dt, 0.0, Vec3(0.7, 0.0, 0.0), s);
  EXPECT_TRUE(g.camera_blind(1));
  EXPECT_FALSE(g.camera_blind(0));
  EXPECT_FALSE(g.camera_blind(2));
  // Now the track is centred in the camera that sees with the least turn: front (90 deg) or
  // right (270 deg the other way, -90): the front.
  const GazeDecision d = g.decide(k * dt, 0.0, Vec3(0.7, 0.0, 0.0), s);
  EXPECT_EQ(d.mode, GazeMode::kAttend);
  EXPECT_NEAR(d.target_yaw_rad, M_PI / 2.0, 1e-12);
  // A drone tracked in the left camera's view clears it.
  s.tracks.push_back(track("drone3", Vec3(0.3, 3.0, 0.0), false));
  ++k;
  g.decide(k * dt, 0.0, Vec3(0.7, 0.0, 0.0), s);
  EXPECT_FALSE(g.camera_blind(1));
}

TEST(Gaze, OnlyTheInnerViewJudgesACameraAndAStalledCallerDoesNotBlindItAtOnce) {
  GazeParams p = on();
  p.attend_camera_yaw_rad = {0.0, M_PI / 2.0};
  p.attend_camera_hfov_rad = {1.6, 1.6};
  Gaze g(p);
  RelativeStates s;
  // 0.75 rad off the front axis: inside the half field of view (0.8) but outside its inner 0.8 (0.64).
  s.tracks.push_back(track("drone2", Vec3(2.0 * std::cos(0.75), 2.0 * std::sin(0.75), 0.0), true));
  for (int k = 0; k < 90; ++k) g.decide(k / 30.0, 0.0, Vec3(0.7, 0.0, 0.0), s);
  EXPECT_FALSE(g.camera_blind(0)) << "edge of the view";
  EXPECT_FALSE(g.camera_blind(1));
  Gaze h(p);
  s.tracks[0].p_rel_world_m = Vec3(2.0, 0.0, 0.0);  // the front's centre
  h.decide(0.0, 0.0, Vec3(0.7, 0.0, 0.0), s);
  h.decide(5.0, 0.0, Vec3(0.7, 0.0, 0.0), s);  // 5 s later: counts as 0.2 s
  EXPECT_FALSE(h.camera_blind(0));
  GazeParams never = p;
  never.blind_after_s = 0.0;
  Gaze n(never);
  for (int k = 0; k < 300; ++k) n.decide(k / 30.0, 0.0, Vec3(0.7, 0.0, 0.0), s);
  EXPECT_FALSE(n.camera_blind(0)) << "blind_after_s 0: never";
}

TEST(Gaze, WhenEveryCameraIsBlindItStillTurnsTheLeastWay) {
  GazeParams p = on();
  p.attend_camera_hfov_rad = {1.6};
  Gaze g(p);
  RelativeStates s;
  s.tracks.push_back(track("drone2", Vec3(2.0, 0.0, 0.0), true));
  for (int k = 0; k < 60; ++k) g.decide(k / 30.0, 0.0, Vec3(0.7, 0.0, 0.0), s);
  ASSERT_TRUE(g.camera_blind(0));
  EXPECT_NEAR(g.decide(2.0, 0.0, Vec3(0.7, 0.0, 0.0), s).target_yaw_rad, 0.0, 1e-12);
}

GazeParams three_cameras_with_image_blindness() {
  GazeParams p = on();
  p.attend_camera_yaw_rad = {0.0, M_PI / 2.0, -M_PI / 2.0};  // front, left, right
  p.attend_camera_hfov_rad = {1.6, 1.6, 1.6};
  p.image_blindness = true;
  return p;
}

// Where the sweep lies over one period (course +x, heading 0): its lowest and highest target.
std::pair<double, double> sweep_range(Gaze& g, const RelativeStates& s, double from_s) {
  double lo = 10.0, hi = -10.0;
  for (int k = 0; k <= 400; ++k) {
    const GazeDecision d = g.decide(from_s + k * g.params().scan_period_s / 400.0, 0.0, Vec3(0.7, 0.0, 0.0), s);
    EXPECT_EQ(d.mode, GazeMode::kScan);
    lo = std::min(lo, d.target_yaw_rad);
    hi = std::max(hi, d.target_yaw_rad);
  }
  return {lo, hi};
}

TEST(Gaze, WithTheFrontBlindByItsImagesItSweepsTheCourseWithTheSeeingCameraNearestTheFront) {
  Gaze g(three_cameras_with_image_blindness());
  const double a = g.params().scan_amplitude_rad;
  RelativeStates s;  // nobody tracked: the sweep
  s.blind_cameras = 0b001;  // the front camera
  auto [lo, hi] = sweep_range(g, s, 0.0);
  EXPECT_TRUE(g.camera_blind(0));
  EXPECT_FALSE(g.camera_blind(1));
  // The left camera (mounted at +90 deg, listed before the right) looks along the course: the
  // heading sweeps about -90 deg.
  EXPECT_NEAR(lo, -M_PI / 2.0 - a, 1e-9);
  EXPECT_NEAR(hi, -M_PI / 2.0 + a, 1e-9);
  // The left one blind too: the right camera leads, the heading about +90 deg.
  s.blind_cameras = 0b011;
  std::tie(lo, hi) = sweep_range(g, s, 10.0);
  EXPECT_NEAR(lo, M_PI / 2.0 - a, 1e-9);
  EXPECT_NEAR(hi, M_PI / 2.0 + a, 1e-9);
  // The front sees again (its frames have contrast): the course's own sweep, at once.
  s.blind_cameras = 0b010;
  std::tie(lo, hi) = sweep_range(g, s, 20.0);
  EXPECT_FALSE(g.camera_blind(0));
  EXPECT_NEAR(lo, -a, 1e-9);
  EXPECT_NEAR(hi, a, 1e-9);
  // Every camera blind: nothing better to look with, the course's sweep.
  s.blind_cameras = 0b111;
  std::tie(lo, hi) = sweep_range(g, s, 30.0);
  EXPECT_NEAR(lo, -a, 1e-9);
  EXPECT_NEAR(hi, a, 1e-9);
}

TEST(Gaze, ATrackIsCentredInACameraThatSeesWhenTheNearestOneIsBlindByItsImages) {
  Gaze g(three_cameras_with_image_blindness());
  RelativeStates s;
  s.tracks.push_back(track("drone2", Vec3(2.0, 0.3, 0.0), false));  // ahead, tracked
  s.blind_cameras = 0b001;
  // The front would need the least turn; blind, the left (turn -81 deg) or the right (+99): left.
  const GazeDecision d = g.decide(0.0, 0.0, Vec3(0.7, 0.0, 0.0), s);
  EXPECT_EQ(d.mode, GazeMode::kAttend);
  EXPECT_NEAR(d.target_yaw_rad, std::atan2(0.3, 2.0) - M_PI / 2.0, 1e-12);
}

TEST(Gaze, WithoutImageBlindnessTheStatesBlindCamerasAreIgnored) {
  GazeParams p = three_cameras_with_image_blindness();
  p.image_blindness = false;
  Gaze g(p);
  RelativeStates s;
  s.blind_cameras = 0b001;
  const auto [lo, hi] = sweep_range(g, s, 0.0);
  EXPECT_FALSE(g.camera_blind(0));
  EXPECT_NEAR(lo, -p.scan_amplitude_rad, 1e-9);
  EXPECT_NEAR(hi, p.scan_amplitude_rad, 1e-9);
  s.tracks.push_back(track("drone2", Vec3(2.0, 0.3, 0.0), false));
  EXPECT_NEAR(g.decide(5.0, 0.0, Vec3(0.7, 0.0, 0.0), s).target_yaw_rad, std::atan2(0.3, 2.0), 1e-12);
  // Bits beyond the rig's cameras name no camera: the course's own sweep.
  Gaze h(three_cameras_with_image_blindness());
  RelativeStates beyond;
  beyond.blind_cameras = 0b1000;
  const auto [lo3, hi3] = sweep_range(h, beyond, 0.0);
  EXPECT_NEAR(lo3, -p.scan_amplitude_rad, 1e-9);
  EXPECT_NEAR(hi3, p.scan_amplitude_rad, 1e-9);
}

TEST(Gaze, WithImageBlindnessAFrontBlindByTheLostTrackRuleMovesTheSweepToo) {
  GazeParams p = three_cameras_with_image_blindness();
  p.attend_range_m = 3.0;
  Gaze g(p);
  RelativeStates s;
  s.tracks.push_back(track("drone2", Vec3(2.0, 0.0, 0.0), true));  // lost, in the front's centre
  for (int k = 0; k < 40; ++k) g.decide(k / 30.0, 0.0, Vec3(0.7, 0.0, 0.0), s);
  ASSERT_TRUE(g.camera_blind(0)) << "1.3 s of a lost track in view and none tracked";
  // It drifts out of attend range; the sweep still passes over the blind front camera.
  s.tracks[0].p_rel_world_m = Vec3(4.0, 0.0, 0.0);
  const auto [lo, hi] = sweep_range(g, s, 2.0);
  EXPECT_NEAR(lo, -M_PI / 2.0 - p.scan_amplitude_rad, 1e-9);
  EXPECT_NEAR(hi, -M_PI / 2.0 + p.scan_amplitude_rad, 1e-9);
}

TEST(Gaze, WithoutAForwardCameraTheSeeingCameraTakesTheLeadingOnesPlace) {
  GazeParams p = on();
  p.attend_camera_yaw_rad = {M_PI / 4.0, -M_PI / 4.0, M_PI};  // front-left, front-right, back
  p.attend_camera_hfov_rad = {1.6, 1.6, 1.6};
  p.image_blindness = true;
  Gaze g(p);
  RelativeStates s;
  s.blind_cameras = 0b100;  // the back camera: the leading one (front-left) sees, no turn
  auto [lo, hi] = sweep_range(g, s, 0.0);
  EXPECT_NEAR(lo, -p.scan_amplitude_rad, 1e-9);
  EXPECT_NEAR(hi, p.scan_amplitude_rad, 1e-9);
  // The front-left one blind: the front-right turns to look where it looked, course + 45 deg.
  s.blind_cameras = 0b001;
  std::tie(lo, hi) = sweep_range(g, s, 10.0);
  EXPECT_NEAR(lo, M_PI / 2.0 - p.scan_amplitude_rad, 1e-9);
  EXPECT_NEAR(hi, M_PI / 2.0 + p.scan_amplitude_rad, 1e-9);
}

TEST(Gaze, TheHeadingErrorIsWrappedSoItTurnsTheShortWay) {
  Gaze g(on());
  RelativeStates s;
  s.tracks.push_back(track("drone2", Vec3(-2.0, -0.1, 0.0), false));  // bearing ~ -177 deg
  const GazeDecision d = g.decide(0.0, 3.0, Vec3(0.7, 0.0, 0.0), s);  // yaw 172 deg: 11 deg to the left
  EXPECT_GT(d.yaw_rate_radps, 0.0);
  EXPECT_LT(d.yaw_rate_radps, 0.5);
}

TEST(Gaze, WhenThePilotStopsItKeepsScanningAboutTheLastCourse) {
  Gaze g(on());
  g.decide(0.0, 0.0, Vec3(-0.7, 0.0, 0.0), {});
  const GazeDecision d = g.decide(0.0, 0.0, Vec3::Zero(), {});  // triangle(0) = 0: the course itself
  EXPECT_NEAR(std::abs(d.target_yaw_rad), M_PI, 1e-12);
}

TEST(Gaze, NonFiniteInputGivesNoYawRateAndBadParamsNameTheField) {
  Gaze g(on());
  EXPECT_EQ(g.decide(0.0, std::nan(""), Vec3::Zero(), {}).yaw_rate_radps, 0.0);
  EXPECT_EQ(g.decide(0.0, 0.0, Vec3(std::nan(""), 0.0, 0.0), {}).yaw_rate_radps, 0.0);
  RelativeStates s;
  s.tracks.push_back(track("drone2", Vec3(std::nan(""), 0.0, 0.0), true));
  EXPECT_EQ(g.decide(0.0, 0.0, Vec3(0.7, 0.0, 0.0), s).mode, GazeMode::kScan);
  GazeParams two_yaws = on();
  two_yaws.attend_camera_yaw_rad = {0.0, 1.0};  // one field of view for two cameras
  try {
    Gaze bad(two_yaws);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("GazeParams.attend_camera_hfov_rad"), std::string::npos) << e.what();
  }
  GazeParams negative = on();
  negative.blind_after_s = -1.0;
  EXPECT_THROW(Gaze{negative}, std::invalid_argument);
  GazeParams p = on();
  p.max_rate_radps = 0.0;
  try {
    Gaze bad(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("GazeParams.max_rate_radps"), std::string::npos);
  }
}

}  // namespace
}  // namespace orcamesh::avoidance
