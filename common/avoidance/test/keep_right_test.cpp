// The keep-right passing rule (keep_right.hpp): compatible sides from mirrored estimates, its
// hysteresis and release, the cases where it stays out (plain ORCA), and that the command is
// always in ORCA's feasible set when that set is non-empty.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "orcamesh/avoidance/avoidance.hpp"
#include "orcamesh/avoidance/keep_right.hpp"

namespace orcamesh::avoidance {
namespace {

const std::string kOther = "drone2";
const Ellipsoid kShape{0.45, 0.9};  // the pipeline's ORCA ellipsoid

Params keep_right_params() {
  Params p;
  p.passing_rule = PassingRule::kKeepRight;
  return p;
}

// Drives one AvoidanceCore: own velocity, the pilot's and one set of tracks at t, then update(t).
Decision decide(AvoidanceCore& core, double t, const Vec3& v_own, const Vec3& v_pref,
                std::vector<RelativeTrack> tracks) {
  EXPECT_TRUE(core.on_odometry({t, v_own}));
  EXPECT_TRUE(core.on_preferred({t, v_pref}));
  EXPECT_TRUE(core.on_relative_states({t, std::move(tracks)}));
  return core.update(t);
}

RelativeTrack track(const Vec3& p, const Vec3& v, double sigma_m = 0.05, const std::string& name = kOther) {
  RelativeTrack t;
  t.drone = name;
  t.p_rel_world_m = p;
  t.v_rel_world_mps = v;
  t.covariance = Mat6::Identity() * (sigma_m * sigma_m);
  return t;
}

// The rule alone on one estimate.
struct RuleProbe {
  KeepRightRule rule{KeepRightParams{}, kShape, kShape};
  Mat6 cov = Mat6::Identity() * 0.0025;
  KeepRightOutput at(double t, const Vec3& p, const Vec3& v) {
    const EncounterEstimate e{&kOther, p, v, &cov};
    return rule.update(t, std::span<const EncounterEstimate>(&e, 1));
  }
};

// Push of a half-space on the pilot's velocity, as the dance criterion reads it (scoring's
// correction_push, re-stated here: the avoidance core does not link scoring).
Vec3 push(const orca::Plane& plane, const Vec3& v_pref) {
  return std::max(0.0, plane.normal.dot(plane.point_mps - v_pref)) * plane.normal;
}

TEST(KeepRight, RightOfTheLineOfSightIsHorizontalAndOddSoTwoDronesAlwaysChooseOppositeWorldSides) {
  EXPECT_NEAR((KeepRightRule::right_of(Vec3(5, 0, 0)) - Vec3(0, -1, 0)).norm(), 0.0, 1e-15);
  std::mt19937_64 rng(15);
  std::normal_distribution<double> g(0.0, 3.0);
  for (int k = 0; k < 200; ++k) {
    const Vec3 p(g(rng), g(rng), g(rng));
    const Vec3 r = KeepRightRule::right_of(p);
    if (std::hypot(p.x(), p.y()) < kMinHorizontalRange_m) continue;
    EXPECT_NEAR(r.norm(), 1.0, 1e-12);
    EXPECT_EQ(r.z(), 0.0);
    EXPECT_NEAR(r.dot(p), 0.0, 1e-12);
    EXPECT_EQ(KeepRightRule::right_of(-p), -r);
  }
  EXPECT_TRUE(KeepRightRule::right_of(Vec3(0.01, 0.01, 3.0)).isZero()) << "straight above: no left or right";
}

// The paper's dance: both drones' relative-velocity estimates carry a sideways error of the same
// WORLD sign (e.g. from their differently rotated heading estimates). The two estimates are
// mirror images of one another except for that error.
struct MirroredHeadOn {
  double range_m;
  double closing_mps = 1.4;
  double error_mps = 0.08;
  RelativeTrack seen_by_a() const { return track(Vec3(range_m, 0, 0), Vec3(-closing_mps, error_mps, 0)); }
  RelativeTrack seen_by_b() const { return track(Vec3(-range_m, 0, 0), Vec3(closing_mps, error_mps, 0)); }
};

TEST(KeepRight, GivenMirroredHeadOnEstimatesThatMakePlainOrcaPickOneWorldSideThenKeepRightPicksOppositeSides) {
  const Vec3 va(0.7, 0, 0), vb(-0.7, 0, 0);
  // Control: plain ORCA, 3 m apart (inside the horizon): both pushed to the same world side.
  {
    const MirroredHeadOn near{3.0};
    AvoidanceCore a, b;
    const Decision da = decide(a, 1.0, va, va, {near.seen_by_a()});
    const Decision db = decide(b, 1.0, vb, vb, {near.seen_by_b()});
    ASSERT_EQ(da.neighbors.size(), 1u);
    ASSERT_EQ(db.neighbors.size(), 1u);
    const Vec3 pa = push(da.neighbors[0].constraint.plane, va), pb = push(db.neighbors[0].constraint.plane, vb);
    ASSERT_GT(pa.norm(), 0.05);
    ASSERT_GT(pb.norm(), 0.05);
    EXPECT_GT(pa.dot(pb), 0.0) << "the test case is a dance case for plain ORCA";
  }
  // Keep right, 6 m apart (first seen): each biased to its own right, opposite in the world.
  const MirroredHeadOn far{6.0};
  AvoidanceCore a(keep_right_params()), b(keep_right_params());
  const Decision da = decide(a, 1.0, va, va, {far.seen_by_a()});
  const Decision db = decide(b, 1.0, vb, vb, {far.seen_by_b()});
  ASSERT_TRUE(da.neighbors.at(0).keep_right);
  ASSERT_TRUE(db.neighbors.at(0).keep_right);
  const Vec3 bias_a = da.orca_preferred_velocity_mps - va, bias_b = db.orca_preferred_velocity_mps - vb;
  const double speed = KeepRightParams{}.bias_speed_mps;
  EXPECT_NEAR((bias_a - Vec3(0, -speed, 0)).norm(), 0.0, 1e-12) << "drone a faces +x: its right is -y";
  EXPECT_NEAR((bias_a + bias_b).norm(), 0.0, 1e-12);
  EXPECT_LT(da.cmd_velocity_mps.y(), -0.1);
  EXPECT_GT(db.cmd_velocity_mps.y(), 0.1);
  EXPECT_EQ(da.preferred_velocity_mps, va) << "the status keeps the pilot's velocity";
}

// Two point-mass drones that track their commands with a lag, each avoiding from its own
// estimates (truth plus the same-world-sign velocity error of the paper's dance, plus seeded
// noise), 30 Hz, flown until they have passed.
struct PassResult {
  double longest_same_side_s = 0.0;
  double min_distance_m = 1e9;
  double final_y_a = 0.0, final_y_b = 0.0;
};

PassResult fly_head_on(const Params& params, std::uint64_t seed) {
  const double dt = 1.0 / 30.0, gain = 2.0, error_mps = 0.08;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise_p(0.0, 0.03), noise_v(0.0, 0.03);
  Vec3 pa(-4, 0, 2), pb(4, 0, 2), va(0.7, 0, 0), vb(-0.7, 0, 0);
  const Vec3 pref_a = va, pref_b = vb;
  AvoidanceCore a(params), b(params);
  PassResult r;
  double run_s = 0.0;
  for (int k = 1; k <= 400; ++k) {
    const double t = k * dt;
    auto seen = [&](const Vec3& p_rel, const Vec3& v_rel) {
      return track(p_rel + Vec3(noise_p(rng), noise_p(rng), 0), v_rel + Vec3(noise_v(rng), error_mps + noise_v(rng), 0));
    };
    const Decision da = decide(a, t, va, pref_a, {seen(pb - pa, vb - va)});
    const Decision db = decide(b, t, vb, pref_b, {seen(pa - pb, va - vb)});
    const Vec3 ua = push(da.neighbors.at(0).constraint.plane, pref_a);
    const Vec3 ub = push(db.neighbors.at(0).constraint.plane, pref_b);
    const bool same_side = ua.norm() >= 0.05 && ub.norm() >= 0.05 && ua.dot(ub) > 0.0;
    run_s = same_side ? run_s + dt : 0.0;
    r.longest_same_side_s = std::max(r.longest_same_side_s, run_s);
    va += gain * (da.cmd_velocity_mps - va) * dt;
    vb += gain * (db.cmd_velocity_mps - vb) * dt;
    pa += va * dt;
    pb += vb * dt;
    r.min_distance_m = std::min(r.min_distance_m, (pb - pa).norm());
    if (pa.x() > pb.x() + 3.0) break;  // passed
  }
  r.final_y_a = pa.y();
  r.final_y_b = pb.y();
  return r;
}

TEST(KeepRight, GivenTheDanceErrorInClosedLoopWhenBothKeepRightThenEachPassesOnItsOwnRightWithoutASameSideRun) {
  for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
    const PassResult plain = fly_head_on(Params{}, seed);
    EXPECT_GE(plain.longest_same_side_s, 0.2) << "seed " << seed << ": plain ORCA dances in this case";
    const PassResult kr = fly_head_on(keep_right_params(), seed);
    EXPECT_LT(kr.longest_same_side_s, 0.2) << "seed " << seed;
    // Each passed the other on its own right: a (facing +x) towards -y, b (facing -x) towards +y.
    // (Their shares differ: the error makes a's predicted pass look clear early, b's late.)
    EXPECT_LT(kr.final_y_a, 0.0) << "seed " << seed;
    EXPECT_GT(kr.final_y_b, 0.0) << "seed " << seed;
    EXPECT_GT(kr.final_y_b - kr.final_y_a, 0.9) << "seed " << seed;
    EXPECT_GT(kr.min_distance_m, 0.9) << "seed " << seed << ": the ORCA ellipsoids (0.45 m each) kept apart";
  }
}

TEST(KeepRight, GivenAnEngagedEncounterThenTheBiasSteersForTheTargetMissNotTheConflictBound) {
  const KeepRightParams kp;
  ASSERT_LT(kp.target_miss, kp.engage_miss);
  const double reach = geometry::minkowski_bound(kShape, kShape).radius_xy_m;  // 0.9 m
  // Closest approach 4 m ahead at 1.4 m/s, the other passing y m to my left (+y: a drone facing
  // +x has its right at -y): the predicted miss is exactly (0, y, 0), normalised y / 0.9.
  auto bias_at_miss = [&](double normalised) {
    RuleProbe probe;
    const KeepRightOutput out = probe.at(0.0, Vec3(4, normalised * reach, 0), Vec3(-1.4, 0, 0));
    EXPECT_TRUE(out.engaged.at(0)) << normalised << ": below engage_miss, a conflict";
    return out.bias_mps.norm();
  };
  EXPECT_NEAR(bias_at_miss(kp.target_miss - kp.bias_ramp - 0.05), kp.bias_speed_mps, 1e-12) << "full below the ramp";
  EXPECT_NEAR(bias_at_miss(kp.target_miss - 0.5 * kp.bias_ramp), 0.5 * kp.bias_speed_mps, 1e-9) << "half way up";
  EXPECT_EQ(bias_at_miss(kp.target_miss + 0.5 * (kp.engage_miss - kp.target_miss)), 0.0)
      << "engaged (the side is held) but already as clear as the target: no drift";
  EXPECT_NEAR(bias_at_miss(-0.3), kp.bias_speed_mps, 1e-12) << "on my right, however close: full";
}

TEST(KeepRight, GivenAnEngagedEncounterWhenEstimatesAreNoisyAcrossTheBandThenItNeverFlipsOrReleases) {
  RuleProbe engaged;
  ASSERT_TRUE(engaged.at(0.0, Vec3(6, 0, 0), Vec3(-1.4, 0, 0)).engaged.at(0));
  std::mt19937_64 rng(42);
  // Lateral velocity noise of 0.25 m/s: the predicted offset at closest approach swings by
  // up to about +-1 m, across the "clearly on my right" band (0.15 m + 2 sigma of the estimate's
  // own covariance) and the conflict bound (normalised 1.5).
  std::normal_distribution<double> lateral(0.0, 0.25);
  int fresh_would_not_engage = 0, biased = 0;
  const int steps = 120;
  for (int k = 1; k <= steps; ++k) {
    const double t = k / 30.0;
    const Vec3 p(6.0 - 1.4 * t, lateral(rng) * 0.2, 0.0);
    const Vec3 v(-1.4, lateral(rng), 0.0);
    const KeepRightOutput out = engaged.at(t, p, v);
    ASSERT_TRUE(out.engaged.at(0)) << "step " << k;
    EXPECT_EQ(out.new_engagements, 0u);
    // At most the bias for this closing speed (closing_ref_mps: slightly above 1.4 m/s when the
    // lateral noise tilts the line of sight).
    const KeepRightParams& kp = engaged.rule.params();
    const double closing = -v.dot(p) / p.norm();
    EXPECT_LE(out.bias_mps.norm(),
              kp.bias_speed_mps * std::clamp(closing / kp.closing_ref_mps, 1.0, kp.max_bias_scale) + 1e-12);
    EXPECT_NEAR(out.bias_mps.dot(KeepRightRule::right_of(p)), out.bias_mps.norm(), 1e-12)
        << "never to the left of the line of sight";
    if (out.bias_mps.norm() > 0.0) ++biased;
    RuleProbe fresh;
    if (!fresh.at(t, p, v).engaged.at(0)) ++fresh_would_not_engage;
  }
  EXPECT_GT(fresh_would_not_engage, steps / 5) << "the noise does cross the engage band";
  EXPECT_GT(biased, steps / 2);
}

TEST(KeepRight, GivenAPassedEncounterThenReleasedOnlyAfterSeparatingForTheHoldTimeAndThenNotReengaged) {
  RuleProbe probe;
  const double hold = probe.rule.params().release_hold_s;
  ASSERT_TRUE(probe.at(0.0, Vec3(2, -0.1, 0), Vec3(-1.4, 0.6, 0)).engaged.at(0));
  // Past the closest approach: separating, but for less than the hold time; then closing again.
  EXPECT_TRUE(probe.at(1.0, Vec3(-0.2, 0.8, 0), Vec3(-1.4, 0.6, 0)).engaged.at(0));
  EXPECT_TRUE(probe.at(1.0 + 0.8 * hold, Vec3(-0.4, 0.9, 0), Vec3(-1.4, 0.6, 0)).engaged.at(0));
  EXPECT_TRUE(probe.at(1.0 + 0.9 * hold, Vec3(-0.4, 0.9, 0), Vec3(1.4, 0.0, 0)).engaged.at(0)) << "closing blip";
  // Separating again: the hold restarts from here.
  const double t0 = 2.0;
  EXPECT_TRUE(probe.at(t0, Vec3(-0.6, 1.0, 0), Vec3(-1.4, 0.6, 0)).engaged.at(0));
  EXPECT_TRUE(probe.at(t0 + 0.99 * hold, Vec3(-1.3, 1.3, 0), Vec3(-1.4, 0.6, 0)).engaged.at(0));
  const KeepRightOutput released = probe.at(t0 + hold, Vec3(-1.4, 1.3, 0), Vec3(-1.4, 0.6, 0));
  EXPECT_FALSE(released.engaged.at(0));
  EXPECT_TRUE(released.bias_mps.isZero());
  EXPECT_FALSE(probe.rule.engaged(kOther));
  for (int k = 1; k <= 30; ++k) {  // moving apart: never engages again
    const double t = t0 + hold + k / 30.0;
    EXPECT_FALSE(probe.at(t, Vec3(-1.4 - 1.4 * k / 30.0, 1.3, 0), Vec3(-1.4, 0.0, 0)).engaged.at(0));
  }
  // A new approach later is a new encounter.
  EXPECT_EQ(probe.at(10.0, Vec3(5, 0, 0), Vec3(-1.4, 0, 0)).new_engagements, 1u);
}

TEST(KeepRight, GivenATrackTheEstimatorDroppedThenItsEncounterIsReleased) {
  RuleProbe probe;
  ASSERT_TRUE(probe.at(0.0, Vec3(5, 0, 0), Vec3(-1.4, 0, 0)).engaged.at(0));
  const KeepRightOutput none = probe.rule.update(0.1, {});
  EXPECT_TRUE(none.bias_mps.isZero());
  EXPECT_FALSE(probe.rule.engaged(kOther));
}

TEST(KeepRight, GivenAsymmetricEncountersThenItStaysOutAndTheCommandIsPlainOrcasExactly) {
  struct Case {
    const char* what;
    Vec3 p, v;
  };
  const Case cases[] = {
      {"clearly passing on my right, in conflict", Vec3(4, -0.5, 0), Vec3(-1.4, 0, 0)},
      {"separating", Vec3(3, 0, 0), Vec3(1.0, 0, 0)},
      {"closest approach 10 s ahead", Vec3(14, 0, 0), Vec3(-1.4, 0, 0)},
      {"a clear miss, 3 m to my left", Vec3(5, 3, 0), Vec3(-1.4, 0, 0)},
      {"a clear miss, 2.2 m below (z-elongated shapes: 1.8 m combined half height)", Vec3(5, 0, -2.9),
       Vec3(-1.4, 0, 0)},
      {"straight above", Vec3(0.01, 0, 3), Vec3(0, 0, -1)},
      {"closing too slowly", Vec3(4, 0, 0), Vec3(-0.1, 0, 0)},
  };
  const Vec3 v_own(0.7, 0, 0);
  for (const Case& c : cases) {
    AvoidanceCore plain, kr(keep_right_params());
    const Decision dp = decide(plain, 1.0, v_own, v_own, {track(c.p, c.v, 0.02)});
    const Decision dk = decide(kr, 1.0, v_own, v_own, {track(c.p, c.v, 0.02)});
    EXPECT_FALSE(dk.neighbors.at(0).keep_right) << c.what;
    EXPECT_EQ(dk.orca_preferred_velocity_mps, v_own) << c.what;
    EXPECT_EQ(dk.cmd_velocity_mps, dp.cmd_velocity_mps) << c.what;
    EXPECT_EQ(kr.counters().keep_right_engagements, 0u) << c.what;
  }
  // The same "clearly on my right" geometry from an uncertain estimate (sigma 0.3 m): the
  // convention decides.
  AvoidanceCore unsure(keep_right_params());
  EXPECT_TRUE(decide(unsure, 1.0, v_own, v_own, {track(Vec3(4, -0.5, 0), Vec3(-1.4, 0, 0), 0.3)}).neighbors.at(0).keep_right);
}

TEST(KeepRight, GivenRandomEncountersThenTheCommandIsInEveryOrcaHalfSpaceWhenFeasibleAndPlainOrcasWhenNot) {
  std::mt19937_64 rng(2015);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> count(1, 4);
  const Params kr_params = keep_right_params();
  int engaged_feasible_changed = 0, engaged_infeasible = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 v_own(1.2 * u(rng), 1.2 * u(rng), 0.3 * u(rng));
    const Vec3 v_pref(1.5 * u(rng), 1.5 * u(rng), 0.3 * u(rng));
    std::vector<RelativeTrack> tracks;
    const int n = count(rng);
    for (int j = 0; j < n; ++j) {
      const Vec3 p(3.0 * u(rng), 3.0 * u(rng), 0.8 * u(rng));
      // Mostly closing in: v_rel pointing back at this drone, with a random part.
      const Vec3 v = -p.normalized() * (1.0 + u(rng)) + 0.5 * Vec3(u(rng), u(rng), 0.2 * u(rng));
      std::string name = "d";
      name += std::to_string(j);
      tracks.push_back(track(p, v, 0.1 * (1.0 + u(rng)), name));
    }
    AvoidanceCore plain, kr(kr_params);
    const Decision dp = decide(plain, 1.0, v_own, v_pref, tracks);
    const Decision dk = decide(kr, 1.0, v_own, v_pref, tracks);
    ASSERT_EQ(dk.mode, Mode::kAvoiding);
    ASSERT_EQ(dk.neighbors.size(), dp.neighbors.size());
    for (std::size_t j = 0; j < dk.neighbors.size(); ++j) {  // the same half-spaces
      EXPECT_EQ(dk.neighbors[j].constraint.plane.point_mps, dp.neighbors[j].constraint.plane.point_mps);
      EXPECT_EQ(dk.neighbors[j].constraint.plane.normal, dp.neighbors[j].constraint.plane.normal);
    }
    EXPECT_EQ(dk.feasible, dp.feasible) << "case " << k;
    const bool engaged = kr.counters().keep_right_engagements > 0;
    if (dk.feasible) {
      for (const NeighborStatus& nb : dk.neighbors) {
        EXPECT_LE(nb.constraint.plane.normal.dot(nb.constraint.plane.point_mps - dk.cmd_velocity_mps), 1e-9)
            << "case " << k;
      }
      EXPECT_LE(dk.cmd_velocity_mps.norm(), kr_params.max_speed_mps + 1e-9) << "case " << k;
      if (engaged && (dk.cmd_velocity_mps - dp.cmd_velocity_mps).norm() > 1e-3) ++engaged_feasible_changed;
    } else {
      EXPECT_EQ(dk.cmd_velocity_mps, dp.cmd_velocity_mps) << "case " << k << ": infeasible -> plain ORCA";
      EXPECT_EQ(dk.orca_preferred_velocity_mps, v_pref) << "case " << k;
      if (engaged) ++engaged_infeasible;
    }
  }
  EXPECT_GT(engaged_feasible_changed, 100) << "the rule did change feasible commands";
  EXPECT_GT(engaged_infeasible, 10) << "and was engaged in infeasible cases";
}

TEST(KeepRight, GivenOneEncounterOverManyUpdatesThenCountedOnceAndTheStatusNamesIt) {
  AvoidanceCore core(keep_right_params());
  const Vec3 v(0.7, 0, 0);
  for (int k = 0; k < 10; ++k) {
    const Decision d = decide(core, 1.0 + k / 30.0, v, v, {track(Vec3(6.0 - 0.05 * k, 0, 0), Vec3(-1.4, 0, 0))});
    EXPECT_TRUE(d.neighbors.at(0).keep_right);
  }
  EXPECT_EQ(core.counters().keep_right_engagements, 1u);
}

// `make` throws std::invalid_argument whose message names `field`.
template <typename Make>
void expect_throws_naming(Make make, const std::string& field) {
  try {
    make();
    ADD_FAILURE() << "no throw for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(KeepRight, GivenAClosingReferenceThenTheBiasGrowsWithTheClosingSpeedUpToItsCapAndNeverBelowTheBase) {
  KeepRightParams scaled;
  scaled.closing_ref_mps = 1.4;
  scaled.max_bias_scale = 2.0;
  const Mat6 cov = Mat6::Identity() * 0.0025;
  // A head-on approach 4 m out at speed c along x: the bias of a fresh rule of each kind. The
  // closing speed is c along the line of sight, c · cos(0.05 / 4) (0.99992 c).
  const Vec3 p(4, -0.05, 0);
  const double along = p.x() / p.norm();
  auto bias_at = [&](const KeepRightParams& params, double c) {
    KeepRightRule rule(params, kShape, kShape);
    const Vec3 v(-c, 0, 0);
    const EncounterEstimate e{&kOther, p, v, &cov};
    const KeepRightOutput out = rule.update(0.0, std::span<const EncounterEstimate>(&e, 1));
    EXPECT_TRUE(out.engaged.at(0)) << "closing at " << c;
    return out.bias_mps;
  };
  KeepRightParams base;
  base.closing_ref_mps = 0.0;  // off
  const double b = base.bias_speed_mps;
  for (double c : {0.7, 1.0, 1.4}) {  // at or below the reference: exactly the unscaled bias
    EXPECT_EQ(bias_at(scaled, c), bias_at(base, c)) << c;
  }
  EXPECT_NEAR(bias_at(base, 2.4).norm(), b, 1e-12) << "without a reference the bias does not grow";
  EXPECT_NEAR(bias_at(scaled, 2.1).norm(), b * 2.1 * along / 1.4, 1e-9);
  EXPECT_NEAR(bias_at(scaled, 4.0).norm(), b * 2.0, 1e-9) << "capped at max_bias_scale";
  // The side is the convention's whatever the size: the right of the line of sight.
  const Vec3 side = bias_at(scaled, 2.4).normalized();
  EXPECT_NEAR(side.dot(KeepRightRule::right_of(p)), 1.0, 1e-12);
}

TEST(KeepRight, GivenInvalidParamsThenConstructionThrowsNamingTheField) {
  KeepRightParams p;
  p.bias_speed_mps = 0.0;
  expect_throws_naming([&] { KeepRightRule rule(p, kShape, kShape); }, "bias_speed_mps");
  Params a = keep_right_params();
  a.keep_right.release_hold_s = std::nan("");
  expect_throws_naming([&] { AvoidanceCore core(a); }, "release_hold_s");
  a = keep_right_params();
  a.keep_right.engage_miss = 0.5;
  expect_throws_naming([&] { AvoidanceCore core(a); }, "engage_miss");
  a = keep_right_params();
  a.keep_right.target_miss = 0.9;
  expect_throws_naming([&] { AvoidanceCore core(a); }, "target_miss");
  a = keep_right_params();
  a.keep_right.target_miss = a.keep_right.engage_miss + 0.1;  // aims wider than what engages
  expect_throws_naming([&] { AvoidanceCore core(a); }, "target_miss");
  a = keep_right_params();
  a.keep_right.closing_ref_mps = -1.0;
  expect_throws_naming([&] { AvoidanceCore core(a); }, "closing_ref_mps");
  a = keep_right_params();
  a.keep_right.max_bias_scale = 0.5;
  expect_throws_naming([&] { AvoidanceCore core(a); }, "max_bias_scale");
  a = keep_right_params();
  a.keep_right.bias_speed_mps = 1.5;  // fine alone, but grown 2x it would exceed 2 m/s
  expect_throws_naming([&] { AvoidanceCore core(a); }, "max_bias_scale");
  Params bad_rule;
  bad_rule.passing_rule = static_cast<PassingRule>(9);
  expect_throws_naming([&] { AvoidanceCore core(bad_rule); }, "passing_rule");
  EXPECT_EQ(passing_rule_from_string("keep_right"), PassingRule::kKeepRight);
  EXPECT_EQ(passing_rule_from_string("plain"), PassingRule::kPlain);
  EXPECT_FALSE(passing_rule_from_string("keep_left"));
}

}  // namespace
}  // namespace orcamesh::avoidance
