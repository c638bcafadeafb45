// The avoidance node's decisions about time, on a fake clock: decide on states, decide alone
// after 0.15 s, hostile stamps, out of order, lost inputs, restart.
#include "orcamesh/node/avoidance_node.hpp"

#include <climits>
#include <cmath>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

namespace orcamesh::node {
namespace {

using geometry::Vec3;

constexpr double kT0 = 1.7e9;  // wall-time-like stamps, as on the mesh

// A drone flying +x at 1 m/s with the other drone 4 m ahead coming at it (head-on).
struct Flight {
  AvoidanceNode node{AvoidanceNodeParams{}};
  std::vector<AvoidanceOutput> decisions;

  void odometry(double t) { node.on_odometry({t, Vec3(1.0, 0.0, 0.0)}, t); }
  void preferred(double t) { node.on_preferred({t, Vec3(1.0, 0.0, 0.0)}, t); }
  avoidance::RelativeStates states(double stamp) const {
    avoidance::RelativeStates s;
    s.stamp_s = stamp;
    avoidance::RelativeTrack tr;
    tr.drone = "drone2";
    tr.p_rel_world_m = Vec3(4.0, 0.05, 0.0);
    tr.v_rel_world_mps = Vec3(-2.0, 0.0, 0.0);
    tr.covariance = avoidance::Mat6::Identity() * 0.01;
    s.tracks.push_back(tr);
    return s;
  }
  bool relative(double stamp, double now) {
    auto out = node.on_relative_states(states(stamp), now);
    if (out) decisions.push_back(*out);
    return out.has_value();
  }
  void poll(double t) {
    if (auto out = node.poll(t)) decisions.push_back(*out);
  }
  // Odometry 60 Hz, preferred 20 Hz, states at 30 Hz unless `states` is false; polls every
  // millisecond, as a service wakes on every input and its wait timeout.
  void fly(double from, double to, bool with_states = true) {
    for (int ms = static_cast<int>((from - kT0) * 1000.0 + 0.5); kT0 + ms * 1e-3 < to - 1e-9; ++ms) {
      const double t = kT0 + ms * 1e-3;
      if (ms % 17 == 0) odometry(t);
      if (ms % 50 == 0) preferred(t);
      if (with_states && ms % 33 == 0) relative(t - 0.003, t);
      poll(t);
    }
  }
  std::size_t count(DecisionCause cause) const {
    std::size_t n = 0;
    for (const auto& d : decisions) n += d.cause == cause;
    return n;
  }
};

TEST(AvoidanceNode, GivenAllInputsWhenStatesArriveThenOneDecisionPerStateAndNoneAlone) {
  Flight f;
  f.fly(kT0, kT0 + 3.0);
  const auto c = f.node.counters();
  EXPECT_EQ(c.decisions_on_states, f.count(DecisionCause::kRelativeStates));
  EXPECT_NEAR(static_cast<double>(c.decisions_on_states), 3.0 * 1000.0 / 33.0, 2.0);
  EXPECT_EQ(c.decisions_alone, 0u);
  EXPECT_EQ(f.decisions.back().decision.mode, avoidance::Mode::kAvoiding);
}

TEST(AvoidanceNode, GivenAStateLateBy120msWhenPolledThenNoSecondDecision) {
  // The 33 Hz of a 30 Hz path: a late frame must not cause a decision of its own.
  Flight f;
  f.fly(kT0, kT0 + 1.0);
  const double t = kT0 + 1.0;
  for (int ms = 0; ms < 120; ++ms) f.poll(t + ms * 1e-3);
  f.relative(t + 0.117, t + 0.120);
  EXPECT_EQ(f.node.counters().decisions_alone, 0u);
}

TEST(AvoidanceNode, GivenNoStatesWhenTimePassesThenDecidesAloneEvery150msAndHovers) {
  Flight f;
  f.fly(kT0, kT0 + 1.0, /*with_states=*/false);
  // First input at kT0: decisions at +0.15, +0.30, ..., +0.90 (six of them).
  EXPECT_EQ(f.count(DecisionCause::kAlone), 6u);
  EXPECT_EQ(f.count(DecisionCause::kRelativeStates), 0u);
  for (const auto& d : f.decisions) {
    EXPECT_EQ(d.decision.mode, avoidance::Mode::kHoverStaleRelative);
    EXPECT_EQ(d.decision.cmd_velocity_mps, Vec3::Zero());
  }
  for (std::size_t k = 1; k < f.decisions.size(); ++k) {
    EXPECT_NEAR(f.decisions[k].decision.stamp_s - f.decisions[k - 1].decision.stamp_s, 0.15, 1.5e-3);
  }
}

TEST(AvoidanceNode, GivenTheEstimatorDiesWhenStatesStopThenLostOnceHoverAloneAndBackWhenTheyReturn) {
  Flight f;
  f.fly(kT0, kT0 + 1.0);
  f.node.take_input_changes();
  f.fly(kT0 + 1.0, kT0 + 2.0, /*with_states=*/false);
  const auto lost = f.node.take_input_changes();
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].input, AvoidanceInput::kRelativeStates);
  EXPECT_TRUE(lost[0].lost);
  EXPECT_EQ(f.decisions.back().cause, DecisionCause::kAlone);
  EXPECT_EQ(f.decisions.back().decision.mode, avoidance::Mode::kHoverStaleRelative);
  const std::size_t alone = f.count(DecisionCause::kAlone);
  EXPECT_GE(alone, 5u);
  // Restart of the estimator: states come back and the node avoids again on them.
  f.fly(kT0 + 2.0, kT0 + 2.2);
  const auto back = f.node.take_input_changes();
  ASSERT_EQ(back.size(), 1u);
  EXPECT_FALSE(back[0].lost);
  EXPECT_EQ(f.decisions.back().cause, DecisionCause::kRelativeStates);
  EXPECT_EQ(f.decisions.back().decision.mode, avoidance::Mode::kAvoiding);
  EXPECT_EQ(f.count(DecisionCause::kAlone), alone);
  // The gap's decisions count as between states; none came before the first states.
  EXPECT_EQ(f.node.counters().decisions_alone_between_states, alone);
}

TEST(AvoidanceNode, GivenAStampAtInt32MaxWhenReceivedThenDroppedAndTheNextGenuineStateDecides) {
  Flight f;
  f.fly(kT0, kT0 + 0.5);
  const double t = kT0 + 0.5;
  EXPECT_FALSE(f.relative(double(INT32_MAX) + 0.999999999, t));
  EXPECT_FALSE(f.node.on_preferred({double(INT32_MAX) + 0.999999999, Vec3(0.0, 5.0, 0.0)}, t));
  EXPECT_FALSE(f.node.on_odometry({double(INT32_MAX), Vec3(0.0, 5.0, 0.0)}, t));
  EXPECT_EQ(f.node.counters().dropped_stamp_ahead, 3u);
  ASSERT_TRUE(f.relative(t + 0.01, t + 0.012));
  EXPECT_EQ(f.decisions.back().decision.mode, avoidance::Mode::kAvoiding);
  EXPECT_NEAR(f.decisions.back().decision.stamp_s, t + 0.012, 1e-9);  // the clock stayed the node's
  EXPECT_NEAR(f.decisions.back().stamp_s, t + 0.01, 1e-9);            // stamped with its data's time
}

TEST(AvoidanceNode, GivenABurstStamped60sAheadWhenReceivedThenAllDroppedAndGenuineInputStillCommands) {
  Flight f;
  f.fly(kT0, kT0 + 0.5);
  const double t = kT0 + 0.5;
  for (int k = 0; k < 20; ++k) {
    EXPECT_FALSE(f.relative(t + 60.0 + k * 0.03, t + k * 1e-4));
    EXPECT_FALSE(f.node.on_odometry({t + 60.0 + k * 0.03, Vec3::Zero()}, t + k * 1e-4));
  }
  EXPECT_EQ(f.node.counters().dropped_stamp_ahead, 40u);
  f.fly(t + 0.01, t + 0.2);  // genuine input: within 0.2 s commands on it again
  EXPECT_EQ(f.decisions.back().cause, DecisionCause::kRelativeStates);
  EXPECT_EQ(f.decisions.back().decision.mode, avoidance::Mode::kAvoiding);
  EXPECT_LT(f.decisions.back().decision.stamp_s, t + 0.2);
}

TEST(AvoidanceNode, GivenOldOrOutOfOrderStatesWhenReceivedThenCountedAndNoDecision) {
  Flight f;
  f.fly(kT0, kT0 + 0.5);
  const double t = kT0 + 0.5;
  const auto before = f.node.counters();
  EXPECT_FALSE(f.relative(t - 5.0, t));  // a replay from 5 s ago
  EXPECT_EQ(f.node.counters().dropped_stamp_old, before.dropped_stamp_old + 1);
  ASSERT_TRUE(f.relative(t - 0.002, t));
  EXPECT_FALSE(f.relative(t - 0.02, t + 0.001));  // older than the newest accepted one
  const auto after = f.node.counters();
  EXPECT_EQ(after.dropped_by_core, before.dropped_by_core + 1);
  EXPECT_EQ(after.core.dropped_out_of_order, before.core.dropped_out_of_order + 1);
  EXPECT_EQ(after.decisions_on_states, before.decisions_on_states + 1);
}

TEST(AvoidanceNode, GivenAClockThatStepsBackWhenPolledThenTheNodeKeepsItsNewestTime) {
  Flight f;
  f.fly(kT0, kT0 + 0.3);
  ASSERT_TRUE(f.relative(kT0 + 0.3, kT0 + 0.301));
  f.poll(kT0 + 0.1);  // a clock stepped back by 0.2 s: no decision, nothing goes backwards
  EXPECT_EQ(f.decisions.back().cause, DecisionCause::kRelativeStates);
  ASSERT_TRUE(f.node.next_decision_due_s());
  EXPECT_NEAR(*f.node.next_decision_due_s(), kT0 + 0.301 + timing::kDecideAloneAfter_s, 1e-9);
}

TEST(AvoidanceNode, GivenActiveYawWhenTheStatesStopThenTheGazeLeavesTheStaleTrackAndScans) {
  AvoidanceNodeParams p;
  p.gaze.enabled = true;
  AvoidanceNode node(p);
  Flight f;  // for its states: drone2 4 m ahead, just left of the course
  node.on_odometry({kT0, Vec3(1.0, 0.0, 0.0)}, kT0, 0.5);  // heading 0.5 rad left of the track
  node.on_preferred({kT0, Vec3(1.0, 0.0, 0.0)}, kT0);
  const auto attending = node.on_relative_states(f.states(kT0), kT0);
  ASSERT_TRUE(attending.has_value());
  EXPECT_EQ(attending->gaze, avoidance::GazeMode::kAttend);
  EXPECT_LT(attending->yaw_rate_radps, 0.0);  // turns right, towards drone2
  // Odometry and the pilot go on, the states stop: once they are lost the gaze scans.
  std::optional<AvoidanceOutput> last;
  for (int ms = 1; ms <= 1000; ++ms) {
    const double t = kT0 + ms * 1e-3;
    if (ms % 17 == 0) node.on_odometry({t, Vec3(1.0, 0.0, 0.0)}, t, 0.5);
    if (ms % 50 == 0) node.on_preferred({t, Vec3(1.0, 0.0, 0.0)}, t);
    if (auto out = node.poll(t)) last = out;
  }
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(last->decision.mode, avoidance::Mode::kHoverStaleRelative);
  EXPECT_EQ(last->gaze, avoidance::GazeMode::kScan);
}

TEST(AvoidanceNode, GivenImageBlindnessWhenTheStatesStopThenTheirBlindCamerasAreForgottenToo) {
  AvoidanceNodeParams p;
  p.gaze.enabled = true;
  p.gaze.image_blindness = true;
  p.gaze.attend_camera_yaw_rad = {0.0, M_PI / 2.0};
  p.gaze.attend_camera_hfov_rad = {1.6, 1.6};
  AvoidanceNode node(p);
  node.on_odometry({kT0, Vec3(1.0, 0.0, 0.0)}, kT0, 0.0);
  node.on_preferred({kT0, Vec3(1.0, 0.0, 0.0)}, kT0);
  avoidance::RelativeStates s;
  s.stamp_s = kT0;
  s.blind_cameras = 0b01;  // the forward camera back-lit, nobody tracked
  ASSERT_TRUE(node.on_relative_states(s, kT0).has_value());
  EXPECT_TRUE(node.gaze().camera_blind(0));
  EXPECT_FALSE(node.gaze().camera_blind(1));
  for (int ms = 1; ms <= 1000; ++ms) {
    const double t = kT0 + ms * 1e-3;
    if (ms % 17 == 0) node.on_odometry({t, Vec3(1.0, 0.0, 0.0)}, t, 0.0);
    if (ms % 50 == 0) node.on_preferred({t, Vec3(1.0, 0.0, 0.0)}, t);
    (void)node.poll(t);
  }
  EXPECT_FALSE(node.gaze().camera_blind(0)) << "a stale report must not steer the gaze";
}

}  // namespace
}  // namespace orcamesh::node
