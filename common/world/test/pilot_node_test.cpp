// The pilot's node on a fake clock: no sample before the first view, samples on the mocap
// clock's grid, zero once the view is older than the timeout, the pilot's time from the first
// view it acts on, views that would drag its clock refused.
#include "orcamesh/world/pilot_node.hpp"

#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace orcamesh::world {
namespace {

// Records what it was shown; flies +x at 1 m/s (or returns `out`).
struct RecordingPilot : Pilot {
  std::vector<double> times;
  std::vector<bool> had_bodies;
  std::vector<MocapFrame::Body> last_bodies;
  Vec3 out{1.0, 0.0, 0.0};
  Vec3 preferred_velocity(const PilotView& v) override {
    times.push_back(v.t_s);
    had_bodies.push_back(v.bodies != nullptr);
    if (v.bodies) last_bodies = *v.bodies;
    return out;
  }
};

struct Fixture {
  explicit Fixture(bool watches = true) {
    auto p = std::make_unique<RecordingPilot>();
    pilot = p.get();
    node = std::make_unique<PilotNode>(std::move(p), watches, std::vector<std::string>{"drone1", "drone2"},
                                       PilotNodeParams{0.5, 0.05});
  }
  std::optional<PilotSample> view(double stamp_s, double received_s) {
    std::vector<MocapFrame::Body> bodies(2);
    bodies[0].p_world_m = Vec3(2, 0, 0);  // drone2, first in the frame
    bodies[1].p_world_m = Vec3(1, 0, 0);  // drone1
    return node->on_view(stamp_s, {"drone2", "drone1"}, bodies, received_s);
  }
  RecordingPilot* pilot = nullptr;
  std::unique_ptr<PilotNode> node;
};

TEST(PilotNode, GivenNoViewYetThenNothingIsPublishedAndTheTickIsCountedNoClock) {
  Fixture f;
  EXPECT_FALSE(f.node->tick(10.0));
  EXPECT_FALSE(f.node->tick(10.05));
  EXPECT_EQ(f.node->counters().no_clock, 2u);
  EXPECT_EQ(f.node->counters().samples, 0u);
  EXPECT_TRUE(f.pilot->times.empty());
}

TEST(PilotNode, GivenTheFirstViewThenItIsActedOnStampedWithItsStampAndThePilotsTimeStartsThere) {
  Fixture f;
  const auto s = f.view(500.0, 10.0);  // mocap clock at 500 s (e.g. simulated), caller's clock at 10 s
  ASSERT_TRUE(s);
  EXPECT_EQ(s->stamp_s, 500.0);
  EXPECT_FALSE(s->blind);
  EXPECT_EQ(s->v_world_mps, Vec3(1, 0, 0));
  ASSERT_EQ(f.pilot->times.size(), 1u);
  EXPECT_EQ(f.pilot->times[0], 0.0);
}

TEST(PilotNode, GivenViewsAt100HzThenSamplesFallOnTheWorldGridOfThePeriodWhateverTheCallersClock) {
  Fixture f;
  std::vector<double> stamps;
  // 100 Hz of mocap, the world at half real time (0.01 s of mocap per 0.02 s of wall).
  for (int k = 0; k <= 30; ++k) {
    if (const auto s = f.view(500.0 + 0.01 * k, 10.0 + 0.02 * k)) stamps.push_back(s->stamp_s);
  }
  ASSERT_EQ(stamps.size(), 7u);  // 0, 0.05, ..., 0.30
  for (std::size_t k = 0; k < stamps.size(); ++k) EXPECT_NEAR(stamps[k], 500.0 + 0.05 * static_cast<double>(k), 1e-9) << k;
  ASSERT_EQ(f.pilot->times.size(), 7u);
  EXPECT_NEAR(f.pilot->times[6], 0.30, 1e-9);  // world time, not the caller's clock
  // Ticks between fresh views publish nothing: the views drive.
  EXPECT_FALSE(f.node->tick(10.61));
}

TEST(PilotNode, GivenAViewSkippingGridPointsThenItIsActedOnAndTheGridKeepsItsPhase) {
  Fixture f;
  ASSERT_TRUE(f.view(0.0, 0.0));
  EXPECT_FALSE(f.view(0.04, 0.04));
  ASSERT_TRUE(f.view(0.13, 0.13));  // 0.05 and 0.10 lost: act on the first view past them
  EXPECT_FALSE(f.view(0.14, 0.14));
  ASSERT_TRUE(f.view(0.15, 0.15));  // back on the grid of the first view
}

TEST(PilotNode, GivenAWatchingPilotThenItSeesTheBodiesInScenarioOrder) {
  Fixture f(true);
  ASSERT_TRUE(f.view(1.0, 1.0));
  ASSERT_EQ(f.pilot->last_bodies.size(), 2u);
  EXPECT_EQ(f.pilot->last_bodies[0].p_world_m, Vec3(1, 0, 0));  // drone1
  EXPECT_EQ(f.pilot->last_bodies[1].p_world_m, Vec3(2, 0, 0));  // drone2
}

TEST(PilotNode, GivenAPilotThatDoesNotWatchThenItIsShownNoBodies) {
  Fixture f(false);
  ASSERT_TRUE(f.view(1.0, 1.0));
  ASSERT_EQ(f.pilot->had_bodies.size(), 1u);
  EXPECT_FALSE(f.pilot->had_bodies[0]);
}

TEST(PilotNode, GivenTheViewOlderThanTheTimeoutThenZeroOncePerPeriodStampedWithTheWorldTimeNowAndCountedBlind) {
  Fixture f;
  ASSERT_TRUE(f.view(500.0, 10.0));
  EXPECT_FALSE(f.node->tick(10.5));  // exactly the timeout: still fresh
  EXPECT_EQ(f.node->counters().blind, 0u);
  const auto s = f.node->tick(10.75);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->blind);
  EXPECT_EQ(s->v_world_mps, Vec3::Zero());
  EXPECT_NEAR(s->stamp_s, 500.75, 1e-12);
  EXPECT_FALSE(f.node->tick(10.76));  // within one period of the last blind sample
  EXPECT_TRUE(f.node->tick(10.80));
  EXPECT_EQ(f.node->counters().blind, 2u);
  EXPECT_EQ(f.node->counters().samples, 3u);
  EXPECT_EQ(f.pilot->times.size(), 1u);  // a blind tick does not ask the pilot
  const auto back = f.view(501.0, 11.0);  // the view comes back, on the grid
  ASSERT_TRUE(back);
  EXPECT_FALSE(back->blind);
  EXPECT_NEAR(f.pilot->times.back(), 1.0, 1e-12);
}

TEST(PilotNode, GivenANonFinitePilotVelocityThenZeroIsPublished) {
  Fixture f;
  f.pilot->out = Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  const auto s = f.view(1.0, 1.0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->v_world_mps, Vec3::Zero());
}

TEST(PilotNode, GivenOneViewStampedFarAheadOrInThePastThenItIsRefusedAndThePilotGoesOnOnTheWorldClock) {
  Fixture f;
  ASSERT_TRUE(f.view(100.0, 10.0));
  EXPECT_FALSE(f.view(2147483647.999999999, 10.01));  // {INT32_MAX, 999999999}
  EXPECT_FALSE(f.view(160.0, 10.02));                 // 60 s ahead after 20 ms of wall time
  EXPECT_FALSE(f.view(99.0, 10.03));                  // the past
  EXPECT_FALSE(f.view(std::numeric_limits<double>::quiet_NaN(), 10.035));
  EXPECT_EQ(f.node->counters().refused_views, 4u);
  const auto s = f.view(100.05, 10.05);  // the genuine clock goes on
  ASSERT_TRUE(s);
  EXPECT_EQ(s->stamp_s, 100.05);
  EXPECT_NEAR(f.pilot->times.back(), 0.05, 1e-9);
  EXPECT_EQ(f.node->counters().clock_resets, 0u);
}

TEST(PilotNode, GivenABurstAheadWhileTheWorldGoesOnThenEveryOneOfItIsRefused) {
  Fixture f;
  ASSERT_TRUE(f.view(100.0, 10.0));
  // A burst 60 s ahead, 10 ms apart: refused while fewer than kReanchorAfter agree.
  for (int k = 0; k < kReanchorAfter - 1; ++k) EXPECT_FALSE(f.view(160.0 + 0.01 * k, 10.01 + 0.01 * k)) << k;
  EXPECT_EQ(f.node->counters().clock_resets, 0u);
  // Genuine views interleaved break the run: the burst never takes over while the world goes on.
  ASSERT_TRUE(f.view(100.1, 10.1));
  EXPECT_FALSE(f.view(160.2, 10.11));
  EXPECT_EQ(f.node->counters().clock_resets, 0u);
}

TEST(PilotNode, GivenTheWorldRestartedOnAnEarlierClockThenAfterTenViewsThePilotStartsAgainFromZero) {
  Fixture f;
  ASSERT_TRUE(f.view(100.0, 10.0));
  ASSERT_TRUE(f.view(100.05, 10.05));
  std::optional<PilotSample> last;
  for (int k = 0; k < kReanchorAfter; ++k) last = f.view(20.0 + 0.01 * k, 11.0 + 0.01 * k);
  EXPECT_EQ(f.node->counters().clock_resets, 1u);
  ASSERT_TRUE(last);  // the restart's view is a first view: acted on at the pilot's time zero
  EXPECT_NEAR(last->stamp_s, 20.0 + 0.01 * (kReanchorAfter - 1), 1e-9);
  EXPECT_EQ(f.pilot->times.back(), 0.0);
  EXPECT_EQ(f.node->counters().refused_views, static_cast<std::uint64_t>(kReanchorAfter));
}

TEST(PilotNode, OnlyStraightAndMaliciousPilotsWatchTheScene) {
  EXPECT_TRUE(watches_scene(PilotSpec::Type::straight));
  EXPECT_TRUE(watches_scene(PilotSpec::Type::malicious));
  EXPECT_FALSE(watches_scene(PilotSpec::Type::stationary));
  EXPECT_FALSE(watches_scene(PilotSpec::Type::gamepad));
}

TEST(PilotNode, GivenNoPilotOrABadTimeoutThenConstructionThrows) {
  EXPECT_THROW(PilotNode(nullptr, false, {}, {}), std::invalid_argument);
  EXPECT_THROW(PilotNode(std::make_unique<StationaryPilot>(), false, {}, PilotNodeParams{0.0}),
               std::invalid_argument);
  EXPECT_THROW(PilotNode(std::make_unique<StationaryPilot>(), false, {}, PilotNodeParams{0.5, 0.0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace orcamesh::world
