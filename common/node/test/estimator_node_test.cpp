// The estimator node's decisions about time, on a fake clock: when states are published
// (inputs / frames), the odometry fallback, withholding while odometry is lost, stamps.
#include "orcamesh/node/estimator_node.hpp"

#include <climits>
#include <cmath>

#include <gtest/gtest.h>

namespace orcamesh::node {
namespace {

constexpr double kT0 = 1.7e9;

EstimatorNodeParams params(StatesOn on) {
  EstimatorNodeParams p;
  p.core.own_drone = "drone1";
  p.core.camera = vision::CameraModel::from_horizontal_fov(640, 360, 92.0 * M_PI / 180.0);
  p.states_on = on;
  return p;
}

struct Drone {
  EstimatorNode node;
  std::size_t on_frames = 0, on_odometry = 0;
  explicit Drone(StatesOn on) : node(params(on)) {}

  void odometry(double stamp, double now) {
    const auto s = estimation::OdometrySample::from_body_velocity(stamp, estimation::Vec3(1.0, 0.0, 0.0),
                                                                  estimation::Quat::Identity());
    if (auto out = node.on_odometry(s, now)) ++(out->cause == PublishCause::kFrame ? on_frames : on_odometry);
  }
  void frame(double stamp, double now) {
    vision::DetectionFrame f;
    f.stamp_s = stamp;  // nobody in view: still a frame the filter applies
    if (auto out = node.on_detections(f, now)) ++(out->cause == PublishCause::kFrame ? on_frames : on_odometry);
  }
  // Odometry 60 Hz, frames 30 Hz (each 5 ms after its stamp), for [from, to) on a 1 ms clock.
  void fly(double from, double to, bool frames = true, bool odometry_on = true) {
    for (int ms = static_cast<int>(std::lround((from - kT0) * 1000.0)); kT0 + ms * 1e-3 < to - 1e-9; ++ms) {
      const double t = kT0 + ms * 1e-3;
      if (odometry_on && ms % 17 == 0) odometry(t, t + 0.0005);
      if (frames && ms % 33 == 5) frame(t - 0.005, t);
      node.poll(t);
    }
  }
};

TEST(EstimatorNode, GivenStatesOnInputsThenOnePublicationPerAppliedFrameAndOdometrySample) {
  Drone d(StatesOn::kInputs);
  d.fly(kT0, kT0 + 2.0);
  const auto c = d.node.counters();
  EXPECT_EQ(d.on_frames, c.core.frames_applied);
  EXPECT_EQ(d.on_odometry, c.core.odometry_applied);
  EXPECT_NEAR(static_cast<double>(d.on_frames), 2000.0 / 33.0, 2.0);
  EXPECT_NEAR(static_cast<double>(d.on_odometry), 2000.0 / 17.0, 2.0);
}

TEST(EstimatorNode, GivenStatesOnFramesThenOnePublicationPerAppliedFrameOnly) {
  Drone d(StatesOn::kFrames);
  d.fly(kT0, kT0 + 2.0);
  const auto c = d.node.counters();
  EXPECT_EQ(d.on_frames, c.core.frames_applied);
  EXPECT_LE(d.on_odometry, 2u);  // at most before the first frame
  EXPECT_EQ(c.published_on_odometry, d.on_odometry);
}

TEST(EstimatorNode, GivenStatesOnFramesWhenTheDetectorStopsThenOdometryPublishesAfterThreeFramePeriods) {
  Drone d(StatesOn::kFrames);
  d.fly(kT0, kT0 + 1.0);
  const std::size_t before = d.on_odometry;
  d.fly(kT0 + 1.0, kT0 + 2.0, /*frames=*/false);
  // The last frame was applied just before kT0 + 1.0: from 0.1 s later every odometry sample
  // publishes (about 0.9 s at 60 Hz), none before that.
  EXPECT_NEAR(static_cast<double>(d.on_odometry - before), 0.9 * 60.0, 3.0);
  // Frames return: states on frames only again.
  d.fly(kT0 + 2.0, kT0 + 3.0);
  const std::size_t after_return = d.on_odometry;
  d.fly(kT0 + 3.0, kT0 + 4.0);
  EXPECT_EQ(d.on_odometry, after_return);
}

// What the multihost tests judge from the counters line: with states on frames, the states on
// odometry are exactly the odometry samples applied while frames were missing, in both modes
// counted the same way, however long the gap (a stalled detector or camera).
TEST(EstimatorNode, OdometryAppliedWhileFramesWereMissingIsCountedAndIsWhatPublishesOnFrames) {
  for (StatesOn on : {StatesOn::kFrames, StatesOn::kInputs}) {
    Drone d(on);
    d.fly(kT0, kT0 + 1.0);
    const auto c0 = d.node.counters();
    EXPECT_LE(c0.odometry_applied_frames_missing, 2u);  // at most before the first frame
    d.fly(kT0 + 1.0, kT0 + 1.5, /*frames=*/false);
    d.fly(kT0 + 1.5, kT0 + 2.5);
    const auto c = d.node.counters();
    const double gap = static_cast<double>(c.odometry_applied_frames_missing - c0.odometry_applied_frames_missing);
    EXPECT_NEAR(gap, 0.4 * 60.0, 3.0);  // the 0.5 s gap less the 0.1 s before frames count as missing
    if (on == StatesOn::kFrames) {
      EXPECT_EQ(c.published_on_odometry, c.odometry_applied_frames_missing);
    } else {
      EXPECT_EQ(c.published_on_odometry, c.core.odometry_applied);
    }
  }
}

TEST(EstimatorNode, GivenOdometryLostThenStatesAreWithheldAndReturnWithIt) {
  Drone d(StatesOn::kInputs);
  d.fly(kT0, kT0 + 1.0);
  d.node.take_input_changes();
  const std::size_t frames_before = d.on_frames;
  d.fly(kT0 + 1.0, kT0 + 2.0, /*frames=*/true, /*odometry_on=*/false);
  // Within the deadline (0.2 s) frames still publish; after it, nothing.
  EXPECT_LE(d.on_frames - frames_before, 7u);
  EXPECT_GE(d.node.counters().withheld, 20u);
  const auto changes = d.node.take_input_changes();
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].input, EstimatorInput::kOdometry);
  EXPECT_TRUE(changes[0].lost);
  const std::size_t withheld = d.node.counters().withheld;
  d.fly(kT0 + 2.0, kT0 + 2.5);
  EXPECT_EQ(d.node.counters().withheld, withheld);
  EXPECT_GT(d.on_frames, frames_before + 7);
  const auto back = d.node.take_input_changes();
  ASSERT_EQ(back.size(), 1u);
  EXPECT_FALSE(back[0].lost);
}

TEST(EstimatorNode, GivenHostileStampsThenDroppedAndTheFilterKeepsGenuineTime) {
  Drone d(StatesOn::kInputs);
  d.fly(kT0, kT0 + 1.0);
  const double t = kT0 + 1.0;
  // One INT32_MAX stamp and a burst 60 s ahead: all dropped before the filter.
  d.odometry(double(INT32_MAX) + 0.999999999, t);
  for (int k = 0; k < 10; ++k) d.odometry(t + 60.0 + 0.017 * k, t);
  d.frame(t + 60.0, t);
  const auto c = d.node.counters();
  EXPECT_EQ(c.dropped_stamp_ahead, 12u);
  EXPECT_EQ(c.core.rejected_time_jump, 0u);  // nothing reached the core
  ASSERT_TRUE(d.node.estimator().time_s());
  EXPECT_LT(*d.node.estimator().time_s(), t + 0.1);
  // Genuine input is applied and published right away.
  const std::size_t published = d.on_odometry;
  d.fly(t + 0.001, t + 0.2);
  EXPECT_GT(d.on_odometry, published);
  EXPECT_EQ(d.node.counters().core.rejected_stale, 0u);
  // A replay from 10 s ago is dropped too.
  d.odometry(t - 10.0, t + 0.2);
  EXPECT_EQ(d.node.counters().dropped_stamp_old, 1u);
}

TEST(EstimatorNode, GivenARestartedNodeMidFlightThenItPublishesFromItsFirstOdometryOn) {
  Drone d(StatesOn::kInputs);
  d.fly(kT0 + 100.0, kT0 + 100.5);  // a fresh process joining a flight that runs for long
  EXPECT_GT(d.on_odometry, 25u);
  EXPECT_GT(d.on_frames, 12u);
}

}  // namespace
}  // namespace orcamesh::node
