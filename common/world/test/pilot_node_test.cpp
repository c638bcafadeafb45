// The pilot's node on a fake clock: no sample before the first view, stamps on the mocap clock,
// zero once the view is older than the timeout, the pilot's time from the first view it acts on.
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
                                       PilotNodeParams{0.5});
  }
  void view(double stamp_s, double received_s) {
    std::vector<MocapFrame::Body> bodies(2);
    bodies[0].p_world_m = Vec3(2, 0, 0);  // drone2, first in the frame
    bodies[1].p_world_m = Vec3(1, 0, 0);  // drone1
    node->on_view(stamp_s, {"drone2", "drone1"}, bodies, received_s);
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

TEST(PilotNode, GivenAFreshViewThenTheSampleHasTheViewsStampAndThePilotsTimeStartsAtTheFirstView) {
  Fixture f;
  f.view(500.0, 10.0);  // mocap clock at 500 s (e.g. simulated), caller's clock at 10 s
  auto s = f.node->tick(10.1);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->stamp_s, 500.0);
  EXPECT_FALSE(s->blind);
  EXPECT_EQ(s->v_world_mps, Vec3(1, 0, 0));
  f.view(500.25, 10.5);  // the world at half real time: 0.25 s of mocap per 0.5 s of wall
  s = f.node->tick(10.5);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->stamp_s, 500.25);
  ASSERT_EQ(f.pilot->times.size(), 2u);
  EXPECT_EQ(f.pilot->times[0], 0.0);
  EXPECT_NEAR(f.pilot->times[1], 0.25, 1e-12);  // world time, not the caller's clock
}

TEST(PilotNode, GivenAWatchingPilotThenItSeesTheBodiesInScenarioOrder) {
  Fixture f(true);
  f.view(1.0, 1.0);
  ASSERT_TRUE(f.node->tick(1.0));
  ASSERT_EQ(f.pilot->last_bodies.size(), 2u);
  EXPECT_EQ(f.pilot->last_bodies[0].p_world_m, Vec3(1, 0, 0));  // drone1
  EXPECT_EQ(f.pilot->last_bodies[1].p_world_m, Vec3(2, 0, 0));  // drone2
}

TEST(PilotNode, GivenAPilotThatDoesNotWatchThenItIsShownNoBodies) {
  Fixture f(false);
  f.view(1.0, 1.0);
  ASSERT_TRUE(f.node->tick(1.0));
  ASSERT_EQ(f.pilot->had_bodies.size(), 1u);
  EXPECT_FALSE(f.pilot->had_bodies[0]);
}

TEST(PilotNode, GivenTheViewOlderThanTheTimeoutThenZeroStampedWithTheWorldTimeNowAndCountedBlind) {
  Fixture f;
  f.view(500.0, 10.0);
  ASSERT_TRUE(f.node->tick(10.5));  // exactly the timeout: still fresh
  EXPECT_EQ(f.node->counters().blind, 0u);
  const auto s = f.node->tick(10.75);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->blind);
  EXPECT_EQ(s->v_world_mps, Vec3::Zero());
  EXPECT_NEAR(s->stamp_s, 500.75, 1e-12);
  EXPECT_EQ(f.node->counters().blind, 1u);
  EXPECT_EQ(f.node->counters().samples, 2u);
  EXPECT_EQ(f.pilot->times.size(), 1u);  // a blind tick does not ask the pilot
  f.view(501.0, 11.0);                    // the view comes back
  const auto back = f.node->tick(11.0);
  ASSERT_TRUE(back);
  EXPECT_FALSE(back->blind);
  EXPECT_NEAR(f.pilot->times.back(), 1.0, 1e-12);
}

TEST(PilotNode, GivenANonFinitePilotVelocityThenZeroIsPublished) {
  Fixture f;
  f.pilot->out = Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  f.view(1.0, 1.0);
  const auto s = f.node->tick(1.0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->v_world_mps, Vec3::Zero());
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
}

}  // namespace
}  // namespace orcamesh::world
