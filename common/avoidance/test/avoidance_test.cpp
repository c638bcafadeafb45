// The avoidance core: failsafes driven by sample stamps, bad input, and the ORCA command.
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "orcamesh/avoidance/avoidance.hpp"

namespace orcamesh::avoidance {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

RelativeTrack track(const std::string& name, const Vec3& p, const Vec3& v, bool coasting = false) {
  RelativeTrack t;
  t.drone = name;
  t.p_rel_world_m = p;
  t.v_rel_world_mps = v;
  t.coasting = coasting;
  return t;
}

// A core fed fresh samples at t = 10 s: own velocity (1,0,0), preferred (1,0,0).
AvoidanceCore fed_core(std::vector<RelativeTrack> tracks = {}, Params params = {}) {
  AvoidanceCore core(params);
  EXPECT_TRUE(core.on_odometry({10.0, Vec3(1, 0, 0)}));
  EXPECT_TRUE(core.on_preferred({10.0, Vec3(1, 0, 0)}));
  EXPECT_TRUE(core.on_relative_states({10.0, std::move(tracks)}));
  return core;
}

TEST(AvoidanceCore, GivenNoSamplesWhenUpdatedThenHoversForLackOfPreferredVelocity) {
  AvoidanceCore core;
  const Decision d = core.update(0.0);
  EXPECT_EQ(d.mode, Mode::kHoverNoPreferred);
  EXPECT_EQ(d.cmd_velocity_mps, Vec3::Zero());
  EXPECT_EQ(core.counters().hovers, 1u);
}

TEST(AvoidanceCore, GivenFreshSamplesAndNobodyNearWhenUpdatedThenCommandsPreferredClampedToMaxSpeed) {
  AvoidanceCore core = fed_core();
  ASSERT_TRUE(core.on_preferred({10.01, Vec3(3, 4, 0)}));  // 5 m/s asked, 2 m/s allowed
  const Decision d = core.update(10.02);
  EXPECT_EQ(d.mode, Mode::kAvoiding);
  EXPECT_TRUE(d.feasible);
  EXPECT_NEAR((d.cmd_velocity_mps - Vec3(1.2, 1.6, 0)).norm(), 0.0, 1e-12);
  EXPECT_TRUE(d.neighbors.empty());
}

TEST(AvoidanceCore, GivenPreferredOlderThanDeadlineWhenUpdatedThenHovers) {
  AvoidanceCore core = fed_core();
  const double deadline = core.params().preferred_deadline_s;
  ASSERT_TRUE(core.on_odometry({10.0 + deadline + 0.1, Vec3(1, 0, 0)}));
  ASSERT_TRUE(core.on_relative_states({10.0 + deadline + 0.1, {}}));
  EXPECT_EQ(core.update(10.0 + deadline - 1e-9).mode, Mode::kAvoiding);  // just inside
  const Decision d = core.update(10.0 + deadline + 1e-6);
  EXPECT_EQ(d.mode, Mode::kHoverNoPreferred);
  EXPECT_EQ(d.cmd_velocity_mps, Vec3::Zero());
}

TEST(AvoidanceCore, GivenOdometryOlderThanDeadlineWhenUpdatedThenHovers) {
  AvoidanceCore core = fed_core();
  const double late = 10.0 + core.params().odometry_deadline_s + 0.01;
  ASSERT_TRUE(core.on_preferred({late, Vec3(1, 0, 0)}));
  ASSERT_TRUE(core.on_relative_states({late, {}}));
  const Decision d = core.update(late);
  EXPECT_EQ(d.mode, Mode::kHoverNoOdometry);
  EXPECT_EQ(d.cmd_velocity_mps, Vec3::Zero());
}

TEST(AvoidanceCore, GivenRelativeStatesOlderThanDeadlineOrNeverWhenUpdatedThenHovers) {
  AvoidanceCore never;
  ASSERT_TRUE(never.on_odometry({1.0, Vec3::Zero()}));
  ASSERT_TRUE(never.on_preferred({1.0, Vec3(1, 0, 0)}));
  EXPECT_EQ(never.update(1.0).mode, Mode::kHoverStaleRelative);

  AvoidanceCore core = fed_core();
  const double late = 10.0 + core.params().relative_deadline_s + 0.01;
  ASSERT_TRUE(core.on_preferred({late, Vec3(1, 0, 0)}));
  ASSERT_TRUE(core.on_odometry({late, Vec3(1, 0, 0)}));
  const Decision d = core.update(late);
  EXPECT_EQ(d.mode, Mode::kHoverStaleRelative);
  EXPECT_EQ(d.cmd_velocity_mps, Vec3::Zero());
}

TEST(AvoidanceCore, GivenSampleStampedFarInTheFutureWhenUpdatedThenTreatedAsStale) {
  AvoidanceCore core = fed_core();
  ASSERT_TRUE(core.on_preferred({100.0, Vec3(1, 0, 0)}));
  EXPECT_EQ(core.update(10.0).mode, Mode::kHoverNoPreferred);
}

TEST(AvoidanceCore, GivenDroneApproachingHeadOnWhenUpdatedThenCommandEqualsOrcaOnPredictedState) {
  // Drone j 3 m ahead, closing at 2 m/s (v_rel = v_j - v_i = (-2,0,0)); states 20 ms old.
  AvoidanceCore core = fed_core({track("drone2", Vec3(3, 0, 0.1), Vec3(-2, 0, 0))});
  const Decision d = core.update(10.02);
  ASSERT_EQ(d.mode, Mode::kAvoiding);
  ASSERT_EQ(d.neighbors.size(), 1u);
  EXPECT_EQ(d.neighbors[0].drone, "drone2");
  EXPECT_TRUE(d.neighbors[0].constraint.in_velocity_obstacle);
  EXPECT_GT((d.cmd_velocity_mps - Vec3(1, 0, 0)).norm(), 0.1);  // it does avoid

  const Params p;
  orca::Solver solver(orca::SolverParams{p.time_step_s, 1e-9});
  orca::AgentState self;
  self.velocity_mps = Vec3(1, 0, 0);
  self.preferred_velocity_mps = Vec3(1, 0, 0);
  self.shape = p.shape;
  self.max_speed_mps = p.max_speed_mps;
  self.time_horizon_s = p.time_horizon_s;
  orca::Neighbor nb;
  nb.p_rel_m = Vec3(3, 0, 0.1) + Vec3(-2, 0, 0) * 0.02;  // predicted to now
  nb.v_rel_mps = Vec3(-2, 0, 0);
  nb.shape = p.other_shape;
  const orca::Outcome expected = solver.compute(self, std::span<const orca::Neighbor>(&nb, 1));
  EXPECT_NEAR((d.cmd_velocity_mps - expected.new_velocity_mps).norm(), 0.0, 1e-12);
  EXPECT_NEAR((d.neighbors[0].constraint.u_mps - expected.constraints[0].u_mps).norm(), 0.0, 1e-12);
}

TEST(AvoidanceCore, GivenCoastingTrackWhenUpdatedThenItStillConstrainsTheCommand) {
  AvoidanceCore tracked = fed_core({track("drone2", Vec3(3, 0.2, 0), Vec3(-2, 0, 0), false)});
  AvoidanceCore coasting = fed_core({track("drone2", Vec3(3, 0.2, 0), Vec3(-2, 0, 0), true)});
  const Decision a = tracked.update(10.0);
  const Decision b = coasting.update(10.0);
  ASSERT_EQ(b.neighbors.size(), 1u);
  EXPECT_TRUE(b.neighbors[0].coasting);
  EXPECT_EQ(a.cmd_velocity_mps, b.cmd_velocity_mps);
  EXPECT_GT((b.cmd_velocity_mps - Vec3(1, 0, 0)).norm(), 0.1);
}

TEST(AvoidanceCore, GivenASetWithNaNOrAbsurdTracksWhenReceivedThenTheWholeSetIsRefusedAndThePreviousKept) {
  AvoidanceCore core = fed_core({track("good", Vec3(3, 0.2, 0), Vec3(-2, 0, 0))});
  std::vector<RelativeTrack> tracks = {
      track("good", Vec3(2.9, 0.2, 0), Vec3(-2, 0, 0)),
      track("nan_p", Vec3(kNan, 0, 0), Vec3(-2, 0, 0)),
      track("far", Vec3(1e4, 0, 0), Vec3(0, 0, 0)),
      track("fast", Vec3(5, 0, 0), Vec3(-100, 0, 0)),
  };
  tracks.push_back(track("bad_cov", Vec3(4, 0, 0), Vec3(0, 0, 0)));
  tracks.back().covariance(0, 0) = kNan;
  tracks.push_back(track("bad_age", Vec3(4, 0, 0), Vec3(0, 0, 0)));
  tracks.back().age_s = -1.0;
  EXPECT_FALSE(core.on_relative_states({10.01, tracks}));
  EXPECT_EQ(core.counters().dropped_bad_tracks, 5u);
  EXPECT_EQ(core.counters().dropped_bad_relative, 1u);
  const Decision d = core.update(10.02);
  ASSERT_EQ(d.neighbors.size(), 1u) << "the previous, valid set still constrains";
  EXPECT_EQ(d.neighbors[0].drone, "good");
  EXPECT_GT((d.cmd_velocity_mps - Vec3(1, 0, 0)).norm(), 0.1);
  EXPECT_TRUE(d.cmd_velocity_mps.allFinite());
}

TEST(AvoidanceCore, GivenOnlyBadSetsThenTheStatesGoStaleAndTheDroneHovers) {
  AvoidanceCore core(Params{});
  ASSERT_TRUE(core.on_odometry({10.0, Vec3(1, 0, 0)}));
  ASSERT_TRUE(core.on_preferred({10.0, Vec3(1, 0, 0)}));
  EXPECT_FALSE(core.on_relative_states({10.0, {track("nan_p", Vec3(kNan, 0, 0), Vec3(-2, 0, 0))}}));
  const Decision d = core.update(10.0);
  EXPECT_EQ(d.mode, Mode::kHoverStaleRelative);
  EXPECT_EQ(d.cmd_velocity_mps, Vec3::Zero());
}

TEST(AvoidanceCore, GivenNaNOrAbsurdVelocitySamplesWhenReceivedThenDroppedAndPreviousKept) {
  AvoidanceCore core = fed_core();
  EXPECT_FALSE(core.on_preferred({10.01, Vec3(kNan, 0, 0)}));
  EXPECT_FALSE(core.on_preferred({kNan, Vec3(1, 0, 0)}));
  EXPECT_FALSE(core.on_odometry({10.01, Vec3(0, 0, 1e3)}));
  EXPECT_FALSE(core.on_relative_states({kNan, {}}));
  EXPECT_EQ(core.counters().dropped_bad_preferred, 2u);
  EXPECT_EQ(core.counters().dropped_bad_odometry, 1u);
  EXPECT_EQ(core.counters().dropped_bad_relative, 1u);
  const Decision d = core.update(10.02);
  EXPECT_EQ(d.mode, Mode::kAvoiding);
  EXPECT_NEAR((d.cmd_velocity_mps - Vec3(1, 0, 0)).norm(), 0.0, 1e-12);
  // Once the last good preferred velocity ages out, the drone hovers.
  EXPECT_EQ(core.update(10.0 + core.params().preferred_deadline_s + 0.01).mode, Mode::kHoverNoPreferred);
}

TEST(AvoidanceCore, GivenOutOfOrderSamplesWhenReceivedThenDroppedAndCounted) {
  AvoidanceCore core = fed_core();
  EXPECT_FALSE(core.on_preferred({9.9, Vec3(0, 1, 0)}));
  EXPECT_FALSE(core.on_odometry({9.9, Vec3(0, 1, 0)}));
  EXPECT_FALSE(core.on_relative_states({9.9, {}}));
  EXPECT_EQ(core.counters().dropped_out_of_order, 3u);
  EXPECT_NEAR((core.update(10.0).cmd_velocity_mps - Vec3(1, 0, 0)).norm(), 0.0, 1e-12);
}

TEST(AvoidanceCore, GivenSurroundedByConvergingDronesWhenUpdatedThenInfeasibleReportedAndCommandFinite) {
  std::vector<RelativeTrack> tracks;
  const Vec3 dirs[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int k = 0; k < 6; ++k) {
    std::string name = "d";
    name += std::to_string(k);
    tracks.push_back(track(name, 1.5 * dirs[k], -3.0 * dirs[k] - Vec3(1, 0, 0)));
  }
  AvoidanceCore core = fed_core(tracks);
  const Decision d = core.update(10.0);
  EXPECT_EQ(d.mode, Mode::kAvoiding);
  EXPECT_FALSE(d.feasible);
  EXPECT_GT(d.largest_violation_mps, 0.0);
  EXPECT_TRUE(d.cmd_velocity_mps.allFinite());
  EXPECT_LE(d.cmd_velocity_mps.norm(), core.params().max_speed_mps + 1e-12);
  EXPECT_EQ(core.counters().infeasible, 1u);
}

TEST(AvoidanceParams, GivenInvalidFieldWhenConstructedThenThrowsNamingIt) {
  Params p;
  p.relative_deadline_s = 0.0;
  try {
    AvoidanceCore core(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("relative_deadline_s"), std::string::npos) << e.what();
  }
  Params q;
  q.shape.half_height_m = kNan;
  EXPECT_THROW(AvoidanceCore{q}, std::invalid_argument);
  Params r;
  r.max_speed_mps = -1.0;
  EXPECT_THROW(AvoidanceCore{r}, std::invalid_argument);
}

}  // namespace
}  // namespace orcamesh::avoidance

namespace orcamesh::avoidance {
namespace {

// A neighbour closing head-on, near enough that where it is predicted to be moves the command.
AvoidanceCore closing_core(double actuation_delay_s) {
  Params p;
  p.actuation_delay_s = actuation_delay_s;
  return fed_core({track("drone2", Vec3(2.0, 0.3, 0.0), Vec3(-2.0, 0.0, 0.0))}, p);
}

TEST(AvoidanceCore, WithAnActuationDelayTheDecisionDependsOnTheDataNotOnWhenItIsMade) {
  // States stamped 10.0; the command acts at 10.01 at the earliest. Deciding at 10.002 or at
  // 10.009 predicts the neighbour to the same instant: the same command, bit for bit.
  AvoidanceCore early = closing_core(0.01), late = closing_core(0.01);
  const Decision a = early.update(10.002), b = late.update(10.009);
  ASSERT_EQ(a.mode, Mode::kAvoiding);
  EXPECT_EQ(a.cmd_velocity_mps, b.cmd_velocity_mps);
  // Without a delay, the prediction follows the decision's time.
  AvoidanceCore early0 = closing_core(0.0), late0 = closing_core(0.0);
  EXPECT_NE(early0.update(10.002).cmd_velocity_mps, late0.update(10.009).cmd_velocity_mps);
}

TEST(AvoidanceCore, ADecisionLaterThanTheActuationTimePredictsToNow) {
  // Decided at 10.03, past 10.0 + 0.01: the command cannot act before now, so the neighbour is
  // predicted to now, as with no delay at all.
  AvoidanceCore delayed = closing_core(0.01), plain = closing_core(0.0);
  EXPECT_EQ(delayed.update(10.03).cmd_velocity_mps, plain.update(10.03).cmd_velocity_mps);
}

TEST(AvoidanceCore, AnActuationDelayOutsideItsRangeIsRefusedByName) {
  Params p;
  p.actuation_delay_s = -0.001;
  EXPECT_THROW(
      {
        try {
          p.validate();
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("actuation_delay_s"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
}


// Issue 15: with sideways cameras a drone that climbs or descends to avoid loses the other's
// tags; avoid_in_plane keeps the pilot's vertical velocity whenever ORCA allows it.
TEST(AvoidanceCore, GivenADroneAheadAndAboveWhenAvoidingInThePlaneThenTheCommandKeepsThePilotsVerticalVelocity) {
  const std::vector<RelativeTrack> ahead_above{track("drone2", Vec3(2.0, 0.1, 0.3), Vec3(-2.0, 0, 0))};
  AvoidanceCore paper = fed_core(ahead_above);
  const Decision d3 = paper.update(10.0);
  ASSERT_EQ(d3.mode, Mode::kAvoiding);
  EXPECT_LT(d3.cmd_velocity_mps.z(), -0.05) << "the paper's ORCA dives under the neighbour";
  EXPECT_FALSE(d3.vertical_held);

  Params in_plane;
  in_plane.avoid_in_plane = true;
  AvoidanceCore core = fed_core(ahead_above, in_plane);
  const Decision d = core.update(10.0);
  ASSERT_EQ(d.mode, Mode::kAvoiding);
  EXPECT_TRUE(d.feasible);
  EXPECT_TRUE(d.vertical_held);
  EXPECT_NEAR(d.cmd_velocity_mps.z(), 0.0, 1e-9);
  EXPECT_GT(std::abs(d.cmd_velocity_mps.y()), 0.05);
  ASSERT_EQ(d.neighbors.size(), 1u);
  EXPECT_LE(d.neighbors[0].constraint.violation_mps, 1e-9);
  EXPECT_EQ(core.counters().vertical_released, 0u);
}

// With avoid_in_plane alone a crowd whose plane has no velocity of the ORCA set sends the drone
// up or down; avoid_in_plane_always keeps the pilot's vertical velocity then too.
TEST(AvoidanceCore, GivenACrowdClosingInThePlaneWhenAvoidingInThePlaneAlwaysThenTheCommandNeverClimbsOrDescends) {
  std::vector<RelativeTrack> crowd;
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * M_PI * k / 3.0 + 0.2;
    crowd.push_back(track("drone" + std::to_string(k + 2), Vec3(1.3 * std::cos(a), 1.3 * std::sin(a), 0.05 * k),
                          -1.2 * Vec3(std::cos(a), std::sin(a), 0.0)));
  }
  Params in_plane;
  in_plane.avoid_in_plane = true;
  AvoidanceCore when_possible = fed_core(crowd, in_plane);
  const Decision d1 = when_possible.update(10.0);
  ASSERT_EQ(d1.mode, Mode::kAvoiding);
  EXPECT_FALSE(d1.vertical_held);
  EXPECT_GT(std::abs(d1.cmd_velocity_mps.z()), 0.05);
  EXPECT_EQ(when_possible.counters().vertical_released, 1u);
  Params always;
  always.avoid_in_plane_always = true;  // implies avoid_in_plane
  AvoidanceCore core = fed_core(crowd, always);
  const Decision d = core.update(10.0);
  ASSERT_EQ(d.mode, Mode::kAvoiding);
  EXPECT_TRUE(d.vertical_held);
  EXPECT_FALSE(d.feasible);
  EXPECT_NEAR(d.cmd_velocity_mps.z(), 0.0, 1e-12) << "the pilot's vertical velocity";
  EXPECT_TRUE(d.cmd_velocity_mps.allFinite());
  EXPECT_EQ(core.counters().vertical_released, 0u);
  EXPECT_EQ(core.counters().infeasible, 1u);
}

// Issue 15: a coasted track drifts as its covariance grows; coasting_margin_sigmas avoids it
// as a larger drone, never so large that the track would already be in contact.
TEST(AvoidanceCore, GivenACoastingTrackWhenTheMarginIsOnThenItIsAvoidedAsALargerDroneUpToTheCap) {
  const Vec3 ahead(3.0, 0.4, 0.0), closing(-2.0, 0.0, 0.0);
  Params margin;
  margin.coasting_margin_sigmas = 1.0;  // the default covariance is I: sigma 1 m, capped
  margin.coasting_margin_max_m = 0.3;
  AvoidanceCore fixed_core = fed_core({track("drone2", ahead, closing, true)});
  AvoidanceCore grown_core = fed_core({track("drone2", ahead, closing, true)}, margin);
  AvoidanceCore tracked_core = fed_core({track("drone2", ahead, closing, false)}, margin);
  const Decision fixed = fixed_core.update(10.0), grown = grown_core.update(10.0), tracked = tracked_core.update(10.0);
  ASSERT_EQ(grown.mode, Mode::kAvoiding);
  ASSERT_EQ(grown.neighbors.size(), 1u);
  EXPECT_DOUBLE_EQ(grown.neighbors[0].margin_m, 0.3);
  EXPECT_EQ(fixed.neighbors[0].margin_m, 0.0) << "off by default: the paper's shape";
  EXPECT_EQ(tracked.neighbors[0].margin_m, 0.0) << "a measured drone keeps the fixed shape";
  EXPECT_EQ(tracked.cmd_velocity_mps, fixed_core.update(10.0).cmd_velocity_mps);
  // The larger drone asks for the larger correction, away from it (it is to the left).
  EXPECT_GT(grown.neighbors[0].constraint.u_mps.norm(), fixed.neighbors[0].constraint.u_mps.norm() + 0.01);
  EXPECT_LT(grown.cmd_velocity_mps.y(), fixed.cmd_velocity_mps.y() - 0.01);
}

TEST(AvoidanceCore, GivenACoastingTrackNearTheBoundThenTheMarginStopsAtContactAndInsideItIsNone) {
  Params margin;
  margin.coasting_margin_sigmas = 2.0;
  margin.coasting_margin_max_m = 0.5;
  RelativeTrack near = track("drone2", Vec3(1.0, 0.0, 0.0), Vec3(-0.5, 0.0, 0.0), true);
  near.covariance = Mat6::Zero();
  near.covariance(0, 0) = 0.01;  // sigma_x 0.1 m
  near.covariance(1, 1) = 0.04;  // sigma_y 0.2 m: the larger horizontal axis, 2 sigma = 0.4 m
  near.covariance(0, 1) = near.covariance(1, 0) = 0.0;
  // Far enough: the whole 2-sigma growth, below the cap; no vertical variance, no vertical growth.
  RelativeTrack far = near;
  far.p_rel_world_m = Vec3(3.0, 0.0, 0.0);
  AvoidanceCore far_core = fed_core({far}, margin);
  EXPECT_NEAR(far_core.update(10.0).neighbors.at(0).margin_m, 0.4, 1e-12);
  // 1.0 m away, the fixed bound is 0.9 m: the growth stops where the offset touches the grown bound.
  AvoidanceCore near_core = fed_core({near}, margin);
  const Decision d = near_core.update(10.0);
  ASSERT_EQ(d.mode, Mode::kAvoiding);
  const double m = d.neighbors.at(0).margin_m;
  EXPECT_GT(m, 0.05);
  EXPECT_LT(m, 0.4);
  const Ellipsoid grown{margin.other_shape.radius_xy_m + m, margin.other_shape.half_height_m};
  const double n = geometry::normalized_distance(near.p_rel_world_m, geometry::minkowski_bound(margin.shape, grown));
  EXPECT_GE(n, 1.0);
  EXPECT_NEAR(n, 1.0, 1e-6);
  EXPECT_NE(d.neighbors[0].constraint.branch, orca::Branch::kColliding)
      << "the growth never makes a contact for ORCA to escape within one step";
  // Already inside the fixed bound: the fixed shape.
  RelativeTrack inside = near;
  inside.p_rel_world_m = Vec3(0.5, 0.0, 0.0);
  AvoidanceCore inside_core = fed_core({inside}, margin);
  EXPECT_EQ(inside_core.update(10.0).neighbors.at(0).margin_m, 0.0);
}

TEST(AvoidanceCore, GivenABadCoastingMarginThenParamsThrowNamingIt) {
  for (const auto& [field, set] : std::vector<std::pair<std::string, void (*)(Params&)>>{
           {"coasting_margin_sigmas", [](Params& p) { p.coasting_margin_sigmas = -0.5; }},
           {"coasting_margin_sigmas", [](Params& p) { p.coasting_margin_sigmas = std::nan(""); }},
           {"coasting_margin_max_m", [](Params& p) { p.coasting_margin_max_m = 11.0; }},
           {"coasting_margin_max_m", [](Params& p) { p.coasting_margin_max_m = std::nan(""); }}}) {
    Params p;
    set(p);
    try {
      p.validate();
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace orcamesh::avoidance
