#include "orcamesh/scoring/scoring.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace orcamesh::scoring {
namespace {

// A drone flying a straight line p0 + v t, sampled every dt over [0, duration].
DroneRecord straight(const std::string& name, const Vec3& p0, const Vec3& v, double dt, double duration,
                     Ellipsoid shape = {0.3, 0.2}) {
  DroneRecord d;
  d.name = name;
  d.shape = shape;
  std::vector<TruthSample> s;
  const int n = static_cast<int>(std::round(duration / dt));
  for (int k = 0; k <= n; ++k) {
    const double t = k * dt;
    s.push_back({t, p0 + v * t, v});
  }
  d.truth = Trajectory(std::move(s));
  return d;
}

TrialRecord head_on_pair(double dt = 0.01) {
  TrialRecord t;
  t.scenario = "test";
  t.drones.push_back(straight("drone1", Vec3(-4, 0, 2), Vec3(1, 0, 0), dt, 8.0));
  t.drones.push_back(straight("drone2", Vec3(4, 0.0, 2), Vec3(-1, 0, 0), dt, 8.0));
  return t;
}

void add_measured(DroneRecord& obs, const std::string& target, int n, double t0 = 0.5) {
  for (int k = 0; k < n; ++k) obs.estimates.push_back({t0 + k / 30.0, target, Vec3(1, 0, 0), Vec3::Zero(), true});
}

void add_corrections(DroneRecord& obs, const std::string& target, double t0, double t1, const Vec3& u,
                     double dt = 1.0 / 30.0) {
  for (double t = t0; t <= t1 + 1e-9; t += dt) obs.corrections.push_back({t, target, u, u, true});
}

Correction corr(double t, const std::string& target, const Vec3& u) { return {t, target, u, u, true}; }

// ---------------------------------------------------------------------------------------------
// Estimate error

TEST(EstimateError, DistanceUnderestimatedProportionallyShowsNegativeLineOfSightBiasPerBin) {
  TrialRecord t = head_on_pair();
  // drone1 estimates drone2 at 95 % of the true range (along the line of sight), every 0.1 s.
  for (int k = 0; k <= 30; ++k) {
    const double ts = k * 0.1;
    const Vec3 p_true = Vec3(8.0 - 2.0 * ts, 0, 0);
    t.drones[0].estimates.push_back({ts, "drone2", 0.95 * p_true, Vec3::Zero(), true});
  }
  ErrorBinParams bp;
  bp.bin_width_m = 1.0;
  bp.bin_count = 10;
  const EstimateErrorReport r = score_estimate_error({t}, bp);
  EXPECT_EQ(r.used, 31u);
  EXPECT_EQ(r.samples.size(), 31u);
  for (const ErrorBin& b : r.bins) {
    if (b.count == 0) continue;
    double mean_d = 0.0;  // mean true distance of the samples in this bin
    int n = 0;
    for (const ErrorSample& s : r.samples) {
      if (s.true_distance_m >= b.lo_m && s.true_distance_m < b.hi_m) {
        mean_d += s.true_distance_m;
        ++n;
      }
    }
    mean_d /= n;
    EXPECT_NEAR(b.mean_los_m, -0.05 * mean_d, 1e-9) << "bin " << b.lo_m;
    EXPECT_NEAR(b.bias_norm_m, 0.05 * mean_d, 1e-9);
    EXPECT_LT(b.mean_los_m, 0.0);
  }
  // Bias grows with distance: the far bin is more negative than the near bin.
  EXPECT_LT(r.bins[7].mean_los_m, r.bins[2].mean_los_m);
}

TEST(EstimateError, SymmetricLateralNoiseHasZeroBiasAndItsStandardDeviation) {
  TrialRecord t = head_on_pair();
  const double sigma = 0.2;
  for (int k = 0; k < 40; ++k) {
    const double ts = 0.75 + k * 0.001;  // true distance 6.5 m down to 6.42 m: bin [6, 7)
    const double dist = 8.0 - 2.0 * ts;
    const double side = (k % 2 == 0) ? sigma : -sigma;
    t.drones[0].estimates.push_back({ts, "drone2", Vec3(dist, side, 0), Vec3::Zero(), true});
  }
  ErrorBinParams bp;
  bp.bin_width_m = 1.0;
  bp.bin_count = 10;
  const EstimateErrorReport r = score_estimate_error({t}, bp);
  const ErrorBin& used = r.bins[6];
  ASSERT_EQ(used.count, 40u);
  EXPECT_NEAR(used.mean_los_m, 0.0, 1e-9);
  EXPECT_NEAR(used.std_los_m, 0.0, 1e-9);
  EXPECT_NEAR(used.bias_norm_m, 0.0, 1e-9);
  EXPECT_NEAR(used.mean_norm_m, sigma, 1e-9);
  EXPECT_NEAR(used.std_total_m, sigma, 1e-9);
}

TEST(EstimateError, EstimatesWithoutTruthCoastingNonFiniteOrUnknownTargetAreCountedNotBinned) {
  TrialRecord t = head_on_pair();
  auto& e = t.drones[0].estimates;
  e.push_back({9.0, "drone2", Vec3(1, 0, 0), Vec3::Zero(), true});   // after truth ends
  e.push_back({1.0, "drone2", Vec3(6, 0, 0), Vec3::Zero(), false});  // coasting
  e.push_back({1.0, "drone2", Vec3(std::numeric_limits<double>::infinity(), 0, 0), Vec3::Zero(), true});
  e.push_back({1.0, "drone9", Vec3(6, 0, 0), Vec3::Zero(), true});
  e.push_back({1.0, "drone1", Vec3(6, 0, 0), Vec3::Zero(), true});   // itself
  e.push_back({0.0, "drone2", Vec3(8, 0, 0), Vec3::Zero(), true});   // 8 m: beyond 4 bins of 1 m
  e.push_back({2.0, "drone2", Vec3(4, 0, 0), Vec3::Zero(), true});   // 4 m: beyond [0, 4)
  ErrorBinParams bp;
  bp.bin_width_m = 1.0;
  bp.bin_count = 4;
  const EstimateErrorReport r = score_estimate_error({t}, bp);
  EXPECT_EQ(r.outside_truth, 1u);
  EXPECT_EQ(r.coasting_skipped, 1u);
  EXPECT_EQ(r.non_finite, 1u);
  EXPECT_EQ(r.unknown_target, 2u);
  EXPECT_EQ(r.beyond_bins, 2u);
  EXPECT_EQ(r.used, 0u);

  bp.include_coasting = true;
  bp.bin_count = 8;
  const EstimateErrorReport r2 = score_estimate_error({t}, bp);
  EXPECT_EQ(r2.coasting_skipped, 0u);
  EXPECT_EQ(r2.used, 2u);  // coasting at 6 m and the 4 m one; 8 m is still beyond [0, 8)
  EXPECT_EQ(r2.beyond_bins, 1u);
}

TEST(EstimateError, BadBinParametersThrowNamingTheField) {
  ErrorBinParams bp;
  bp.bin_width_m = 0.0;
  EXPECT_THROW(score_estimate_error({}, bp), std::invalid_argument);
  try {
    bp.validate();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bin_width_m"), std::string::npos);
  }
  bp = {};
  bp.bin_count = 0;
  EXPECT_THROW(bp.validate(), std::invalid_argument);
  bp = {};
  bp.min_distance_m = -1.0;
  EXPECT_THROW(bp.validate(), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Separation and collision

TEST(Separation, PassingWithLateralOffsetHasMinimumDistanceEqualToOffsetAndNoCollision) {
  TrialRecord t;
  t.drones.push_back(straight("drone1", Vec3(-4, 0, 2), Vec3(1, 0, 0), 0.01, 8.0));
  t.drones.push_back(straight("drone2", Vec3(4, 0.8, 2), Vec3(-1, 0, 0), 0.01, 8.0));
  const SeparationReport s = score_separation(t.drones[0], t.drones[1]);
  EXPECT_FALSE(s.collision);
  EXPECT_NEAR(s.min_center_distance_m, 0.8, 1e-9);
  EXPECT_NEAR(s.min_center_distance_s, 4.0, 1e-9);
  EXPECT_NEAR(s.min_normalized_distance, 0.8 / 0.6, 1e-9);  // Minkowski bound radius 0.6
  EXPECT_DOUBLE_EQ(s.max_depth_m, 0.0);
}

TEST(Separation, ContactBetweenCoarseSamplesIsFoundExactlyWithTimeDepthAndDuration) {
  // Spheres of radius 0.5 (bound 1.0), closing at 2 m/s from 8 m, sampled only every 0.7 s:
  // contact from t = 3.5 s to 4.5 s, centres coincide at 4 s (depth = bound radius).
  const Ellipsoid ball{0.5, 0.5};
  TrialRecord t;
  t.drones.push_back(straight("drone1", Vec3(-4, 0, 2), Vec3(1, 0, 0), 0.7, 8.4, ball));
  t.drones.push_back(straight("drone2", Vec3(4, 0, 2), Vec3(-1, 0, 0), 0.7, 8.4, ball));
  const SeparationReport s = score_separation(t.drones[0], t.drones[1]);
  ASSERT_TRUE(s.collision);
  EXPECT_NEAR(s.first_contact_s, 3.5, 1e-9);
  EXPECT_NEAR(s.contact_duration_s, 1.0, 1e-9);
  EXPECT_NEAR(s.min_center_distance_m, 0.0, 1e-9);
  EXPECT_NEAR(s.min_center_distance_s, 4.0, 1e-9);
  EXPECT_NEAR(s.max_depth_m, 1.0, 1e-9);
  EXPECT_NEAR(s.max_depth_s, 4.0, 1e-9);
}

TEST(Separation, GrazingPassGivesRadialDepthOfSphereOverlap) {
  // Bound radius 0.6; lateral offset 0.5 => depth 0.1 at closest approach.
  TrialRecord t;
  t.drones.push_back(straight("drone1", Vec3(-4, 0, 2), Vec3(1, 0, 0), 0.01, 8.0, {0.3, 0.3}));
  t.drones.push_back(straight("drone2", Vec3(4, 0.5, 2), Vec3(-1, 0, 0), 0.01, 8.0, {0.3, 0.3}));
  const SeparationReport s = score_separation(t.drones[0], t.drones[1]);
  ASSERT_TRUE(s.collision);
  EXPECT_NEAR(s.max_depth_m, 0.1, 1e-9);
  // Contact while |dx| < sqrt(0.6^2 - 0.5^2), closing at 2 m/s.
  EXPECT_NEAR(s.contact_duration_s, 2.0 * std::sqrt(0.36 - 0.25) / 2.0, 1e-9);
}

TEST(Separation, VerticalStackUsesEllipsoidHalfHeightsNotRadii) {
  // Ellipsoids r = 0.3, h = 0.5: stacked 0.9 m apart overlap (h sum 1.0) though a sphere of
  // radius 0.3 would not; 1.1 m apart they do not.
  const Ellipsoid e{0.3, 0.5};
  for (const double dz : {0.9, 1.1}) {
    TrialRecord t;
    t.drones.push_back(straight("drone1", Vec3(0, 0, 2), Vec3::Zero(), 0.1, 1.0, e));
    t.drones.push_back(straight("drone2", Vec3(0, 0, 2 + dz), Vec3::Zero(), 0.1, 1.0, e));
    const SeparationReport s = score_separation(t.drones[0], t.drones[1]);
    EXPECT_EQ(s.collision, dz < 1.0) << dz;
    EXPECT_NEAR(s.min_normalized_distance, dz / 1.0, 1e-12);
    if (s.collision) {
      EXPECT_NEAR(s.max_depth_m, 1.0 - dz, 1e-12);
      EXPECT_NEAR(s.contact_duration_s, 1.0, 1e-12);
      EXPECT_NEAR(s.first_contact_s, 0.0, 1e-12);
    }
  }
}

TEST(Separation, TrajectoriesThatDoNotOverlapInTimeThrow) {
  DroneRecord a = straight("drone1", Vec3::Zero(), Vec3::Zero(), 0.1, 1.0);
  DroneRecord b;
  b.name = "drone2";
  b.truth = Trajectory({{5.0, Vec3::Ones(), Vec3::Zero()}, {6.0, Vec3::Ones(), Vec3::Zero()}});
  EXPECT_THROW(score_separation(a, b), std::invalid_argument);
  EXPECT_THROW(score_separation(a, DroneRecord{}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Outcomes

TEST(Outcome, OppositeCorrectionsWhileBothTrackGiveSmoothAvoidance) {
  TrialRecord t = head_on_pair();
  add_measured(t.drones[0], "drone2", 30);
  add_measured(t.drones[1], "drone1", 30);
  // Each passes on its own left: drone1 (flying +x) pushed +y, drone2 (flying -x) pushed -y.
  add_corrections(t.drones[0], "drone2", 1.0, 3.0, Vec3(-0.1, 0.5, 0));
  add_corrections(t.drones[1], "drone1", 1.0, 3.0, Vec3(0.1, -0.5, 0));
  const PairOutcome p = score_pair(t, "drone1", "drone2", {});
  EXPECT_EQ(p.outcome, Outcome::Smooth);
  EXPECT_TRUE(p.avoided);
  EXPECT_NEAR(p.both_avoiding_s, 2.0, 0.04);
  EXPECT_DOUBLE_EQ(p.same_side_s, 0.0);
  EXPECT_LT(p.max_u_dot, 0.0);
  EXPECT_TRUE(p.a_tracked_b);
  EXPECT_TRUE(p.b_tracked_a);
}

TEST(Outcome, SameTrueSideForHalfASecondIsAReciprocalDanceWithItsStart) {
  TrialRecord t = head_on_pair();
  add_measured(t.drones[0], "drone2", 30);
  add_measured(t.drones[1], "drone1", 30);
  // 1.0 - 1.5 s: both pushed +y (the dance), then they resolve to opposite sides.
  add_corrections(t.drones[0], "drone2", 1.0, 3.0, Vec3(0, 0.5, 0));
  add_corrections(t.drones[1], "drone1", 1.0, 1.5, Vec3(0, 0.5, 0));
  add_corrections(t.drones[1], "drone1", 1.5 + 1.0 / 30.0, 3.0, Vec3(0, -0.5, 0));
  const PairOutcome p = score_pair(t, "drone1", "drone2", {});
  EXPECT_EQ(p.outcome, Outcome::ReciprocalDance);
  EXPECT_NEAR(p.dance_start_s, 1.0, 1e-9);
  EXPECT_NEAR(p.longest_same_side_s, 0.5 + 1.0 / 30.0, 1e-6);
  EXPECT_NEAR(p.max_u_dot, 1.0, 1e-12);
  EXPECT_NEAR(p.min_u_dot, -1.0, 1e-12);
}

TEST(Outcome, SingleSampleCoincidenceShorterThanMinimumDurationIsNotADance) {
  TrialRecord t = head_on_pair();
  add_measured(t.drones[0], "drone2", 30);
  add_measured(t.drones[1], "drone1", 30);
  add_corrections(t.drones[0], "drone2", 1.0, 3.0, Vec3(0, 0.5, 0));
  t.drones[1].corrections.push_back(corr(1.0, "drone1", Vec3(0, 0.5, 0)));  // one sample same side
  add_corrections(t.drones[1], "drone1", 1.0 + 1.0 / 30.0, 3.0, Vec3(0, -0.5, 0));
  OutcomeParams op;
  const PairOutcome p = score_pair(t, "drone1", "drone2", op);
  EXPECT_EQ(p.outcome, Outcome::Smooth);
  EXPECT_GT(p.longest_same_side_s, 0.0);
  EXPECT_LT(p.longest_same_side_s, op.min_dance_duration_s);
  // With no minimum duration, the same series is a dance: the threshold is what decides.
  op.min_dance_duration_s = 0.0;
  EXPECT_EQ(score_pair(t, "drone1", "drone2", op).outcome, Outcome::ReciprocalDance);
}

TEST(Outcome, RunOfExactlyTheMinimumDurationInThirtiethsOfASecondIsADance) {
  TrialRecord t = head_on_pair();
  add_measured(t.drones[0], "drone2", 30);
  add_measured(t.drones[1], "drone1", 30);
  // Same side on frames k = 30..35 (k/30 s), opposite from k = 36: the run lasts 6/30 s, which
  // is 0.2 s up to rounding of the stamps.
  for (int k = 30; k <= 60; ++k) {
    t.drones[0].corrections.push_back(corr(k / 30.0, "drone2", Vec3(0, 0.5, 0)));
    t.drones[1].corrections.push_back(corr(k / 30.0, "drone1", Vec3(0, k < 36 ? 0.5 : -0.5, 0)));
  }
  const PairOutcome p = score_pair(t, "drone1", "drone2", {});
  EXPECT_NEAR(p.longest_same_side_s, 0.2, 1e-9);
  EXPECT_EQ(p.outcome, Outcome::ReciprocalDance);
}

TEST(Outcome, CorrectionsBelowActiveThresholdAreNoiseNotAvoidance) {
  TrialRecord t = head_on_pair();
  add_measured(t.drones[0], "drone2", 30);
  add_measured(t.drones[1], "drone1", 30);
  add_corrections(t.drones[0], "drone2", 1.0, 3.0, Vec3(0, 0.04, 0));
  add_corrections(t.drones[1], "drone1", 1.0, 3.0, Vec3(0, 0.04, 0));
  const PairOutcome p = score_pair(t, "drone1", "drone2", {});
  EXPECT_EQ(p.outcome, Outcome::Smooth);
  EXPECT_FALSE(p.avoided);
  EXPECT_DOUBLE_EQ(p.both_avoiding_s, 0.0);
}

TEST(Outcome, CorrectionIsHeldOnlyMaxHoldSoAStoppedDroneIsNotAvoiding) {
  TrialRecord t = head_on_pair();
  add_measured(t.drones[0], "drone2", 30);
  add_measured(t.drones[1], "drone1", 30);
  add_corrections(t.drones[0], "drone2", 1.0, 3.0, Vec3(0, 0.5, 0));
  t.drones[1].corrections.push_back(corr(0.9, "drone1", Vec3(0, 0.5, 0)));  // last sample, then silence
  const PairOutcome p = score_pair(t, "drone1", "drone2", {});
  EXPECT_EQ(p.outcome, Outcome::Smooth);
  // Held from 0.9 s to 1.05 s: drone1's samples at 1.0 and 1.0333 see it.
  EXPECT_LT(p.longest_same_side_s, 0.2);
  EXPECT_GT(p.longest_same_side_s, 0.0);
}

TEST(Outcome, DroneThatNeverTrackedTheOtherMakesOneNonCooperative) {
  TrialRecord t = head_on_pair();
  add_measured(t.drones[0], "drone2", 30);
  add_measured(t.drones[1], "drone1", 2);  // two spurious frames: below the minimum of 3
  add_corrections(t.drones[0], "drone2", 1.0, 3.0, Vec3(0, 0.5, 0));
  const PairOutcome p = score_pair(t, "drone1", "drone2", {});
  EXPECT_EQ(p.outcome, Outcome::OneNonCooperative);
  EXPECT_TRUE(p.a_tracked_b);
  EXPECT_FALSE(p.b_tracked_a);
  EXPECT_EQ(p.b_measured, 2u);
}

TEST(Outcome, CoastingEstimatesDoNotCountAsTracking) {
  TrialRecord t = head_on_pair();
  for (int k = 0; k < 30; ++k) t.drones[0].estimates.push_back({1.0 + k * 0.03, "drone2", Vec3(1, 0, 0), Vec3::Zero(), false});
  const PairOutcome p = score_pair(t, "drone1", "drone2", {});
  EXPECT_EQ(p.outcome, Outcome::BothNonCooperative);
  EXPECT_EQ(p.a_measured, 0u);
}

TEST(Outcome, FullDotAndLateralTestsDifferWhenLineOfSightPartsDominate) {
  TrialRecord t = head_on_pair();
  add_measured(t.drones[0], "drone2", 30);
  add_measured(t.drones[1], "drone1", 30);
  // Both brake hard along the line of sight (opposite directions), sidestep a little to the
  // same true side (+y): the full dot product is negative, the lateral parts agree.
  add_corrections(t.drones[0], "drone2", 1.0, 2.0, Vec3(-0.6, 0.1, 0));
  add_corrections(t.drones[1], "drone1", 1.0, 2.0, Vec3(0.6, 0.1, 0));
  OutcomeParams op;
  EXPECT_EQ(score_pair(t, "drone1", "drone2", op).outcome, Outcome::Smooth);
  op.test = DanceTest::Lateral;
  const PairOutcome p = score_pair(t, "drone1", "drone2", op);
  EXPECT_EQ(p.outcome, Outcome::ReciprocalDance);
  EXPECT_NEAR(p.max_u_dot, 1.0, 1e-12);
}

TEST(Outcome, MinCosineRequiresClearAgreementOfSides) {
  TrialRecord t = head_on_pair();
  add_measured(t.drones[0], "drone2", 30);
  add_measured(t.drones[1], "drone1", 30);
  // cos = 0.1: same side by sign, but nearly orthogonal.
  add_corrections(t.drones[0], "drone2", 1.0, 2.0, Vec3(0, 1, 0));
  add_corrections(t.drones[1], "drone1", 1.0, 2.0, Vec3(0, 0.1, std::sqrt(0.99)));
  OutcomeParams op;
  EXPECT_EQ(score_pair(t, "drone1", "drone2", op).outcome, Outcome::ReciprocalDance);
  op.min_cosine = 0.2;
  EXPECT_EQ(score_pair(t, "drone1", "drone2", op).outcome, Outcome::Smooth);
}

TEST(Outcome, CollisionIsReportedBesideTheOutcomeAndTabulatedPerOutcome) {
  TrialRecord hit;
  hit.drones.push_back(straight("drone1", Vec3(-4, 0, 2), Vec3(1, 0, 0), 0.01, 8.0));
  hit.drones.push_back(straight("drone2", Vec3(4, 0, 2), Vec3(-1, 0, 0), 0.01, 8.0));
  const PairOutcome p_hit = score_pair(hit, "drone1", "drone2", {});
  EXPECT_EQ(p_hit.outcome, Outcome::BothNonCooperative);
  EXPECT_TRUE(p_hit.separation.collision);

  TrialRecord ok = head_on_pair();
  ok.drones[1] = straight("drone2", Vec3(4, 1.0, 2), Vec3(-1, 0, 0), 0.01, 8.0);
  add_measured(ok.drones[0], "drone2", 30);
  add_measured(ok.drones[1], "drone1", 30);
  const PairOutcome p_ok = score_pair(ok, "drone1", "drone2", {});
  EXPECT_FALSE(p_ok.separation.collision);

  const OutcomeTable tab = tabulate({p_hit, p_ok, p_ok, p_ok});
  EXPECT_EQ(tab.total, 4u);
  EXPECT_EQ(tab.count[static_cast<int>(Outcome::Smooth)], 3u);
  EXPECT_EQ(tab.count[static_cast<int>(Outcome::BothNonCooperative)], 1u);
  EXPECT_EQ(tab.collisions[static_cast<int>(Outcome::BothNonCooperative)], 1u);
  EXPECT_EQ(tab.total_collisions(), 1u);
  EXPECT_DOUBLE_EQ(tab.percent(Outcome::Smooth), 75.0);
  EXPECT_DOUBLE_EQ(OutcomeTable{}.percent(Outcome::Smooth), 0.0);
}

TEST(Outcome, ScoreTrialScoresEveryUnorderedPairOnce) {
  TrialRecord t = head_on_pair();
  t.drones.push_back(straight("drone3", Vec3(0, 4, 2), Vec3(0, -1, 0), 0.01, 8.0));
  const auto all = score_trial(t, {});
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].a + all[0].b, "drone1drone2");
  EXPECT_EQ(all[1].a + all[1].b, "drone1drone3");
  EXPECT_EQ(all[2].a + all[2].b, "drone2drone3");
}

TEST(Outcome, BadParametersAndUnknownDronesThrow) {
  TrialRecord t = head_on_pair();
  OutcomeParams op;
  op.u_active_mps = 0.0;
  EXPECT_THROW(score_pair(t, "drone1", "drone2", op), std::invalid_argument);
  op = {};
  op.min_cosine = 1.0;
  EXPECT_THROW(op.validate(), std::invalid_argument);
  op = {};
  op.max_hold_s = -1.0;
  EXPECT_THROW(op.validate(), std::invalid_argument);
  op = {};
  op.min_measured_estimates = 0;
  EXPECT_THROW(op.validate(), std::invalid_argument);
  EXPECT_THROW(score_pair(t, "drone1", "drone5", {}), std::out_of_range);
  EXPECT_STREQ(to_string(Outcome::ReciprocalDance), "reciprocal_dance");
}

// ---------------------------------------------------------------------------------------------
// Non-cooperative convergence

TEST(HalvingFit, ExactHalvingPerControlPeriodRecoversThePeriod) {
  // The paper's law: |u| halves every control cycle Δt = 1/30 s. A rising part before the
  // peak (the velocity obstacle appearing) is ignored.
  const double dt = 1.0 / 30.0;
  std::vector<TimedValue> v;
  v.push_back({0.9, 0.1});
  v.push_back({0.95, 0.4});
  for (int k = 0; k < 12; ++k) v.push_back({1.0 + k * dt, 0.8 * std::exp2(-k)});
  const HalvingFit f = fit_halving(v, 1e-3);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.halving_time_s, dt, 1e-9);
  EXPECT_NEAR(f.amplitude, 0.8, 1e-9);
  EXPECT_NEAR(f.t0_s, 1.0, 1e-12);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  EXPECT_EQ(f.used, 10u);  // k = 0..9; 0.8 * 2^-10 < 1e-3 ends the fit
}

TEST(HalvingFit, SeededNoiseStillGivesThePeriodWithinTenPercent) {
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<TimedValue> v;
  for (int k = 0; k < 60; ++k) v.push_back({k * 0.01, 2.0 * std::exp2(-k * 0.01 / 0.1) * std::exp(noise(rng))});
  v[0].value = 2.5;  // make the first sample the peak
  const HalvingFit f = fit_halving(v, 1e-6);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.halving_time_s, 0.1, 0.01);
  EXPECT_GT(f.r2, 0.95);
}

TEST(HalvingFit, FlatOrTooShortSeriesIsNotAFit) {
  std::vector<TimedValue> flat;
  for (int k = 0; k < 10; ++k) flat.push_back({k * 0.1, 1.0});
  const HalvingFit f = fit_halving(flat, 0.5);
  EXPECT_FALSE(f.ok);
  EXPECT_TRUE(std::isinf(f.halving_time_s));
  EXPECT_FALSE(fit_halving({{0.0, 1.0}, {0.1, 0.5}}, 0.01).ok);
  EXPECT_FALSE(fit_halving({}, 0.01).ok);
  EXPECT_THROW(fit_halving({}, 0.0), std::invalid_argument);
}

TEST(CorrectionPush, HalfSpaceMovesPreferredVelocityOnlyWhenViolated) {
  const Vec3 n(0, 1, 0);
  EXPECT_TRUE(correction_push(Vec3(0, 0.3, 0), n, Vec3(1, 0, 0)).isApprox(Vec3(0, 0.3, 0)));
  EXPECT_TRUE(correction_push(Vec3(0, 0.3, 0), n, Vec3(1, 0.5, 0)).isZero());
  EXPECT_TRUE(correction_push(Vec3(0, std::nan(""), 0), n, Vec3(1, 0, 0)).isZero());
}

TEST(Outcome, DanceRuleReadsPushNotRawUWhichFlipsOutsideTheObstacle) {
  TrialRecord t = head_on_pair();
  add_measured(t.drones[0], "drone2", 30);
  add_measured(t.drones[1], "drone1", 30);
  // Opposite sides by push (smooth); drone2's vehicle already left the obstacle, so its raw u
  // points back into it, along drone1's push. A rule on raw u would call this a dance.
  for (double ts = 1.0; ts <= 2.0; ts += 1.0 / 30.0) {
    t.drones[0].corrections.push_back({ts, "drone2", Vec3(0, 0.4, 0), Vec3(0, 0.2, 0), true});
    t.drones[1].corrections.push_back({ts, "drone1", Vec3(0, 0.1, 0), Vec3(0, -0.2, 0), false});
  }
  EXPECT_EQ(score_pair(t, "drone1", "drone2", {}).outcome, Outcome::Smooth);
}

TEST(HalvingFit, CorrectionMagnitudesAreSortedNormsForThatTarget) {
  DroneRecord d;
  d.corrections.push_back(corr(0.2, "drone2", Vec3(0, 3, 4)));
  d.corrections.push_back(corr(0.1, "drone2", Vec3(1, 0, 0)));
  d.corrections.push_back(corr(0.15, "drone3", Vec3(9, 0, 0)));
  Correction outside = corr(0.3, "drone2", Vec3(0, 0, 7));
  outside.in_velocity_obstacle = false;  // u is a margin there, not a correction
  d.corrections.push_back(outside);
  const auto m = correction_magnitudes(d, "drone2");
  ASSERT_EQ(m.size(), 3u);
  EXPECT_DOUBLE_EQ(m[0].t_s, 0.1);
  EXPECT_DOUBLE_EQ(m[1].value, 5.0);
  EXPECT_DOUBLE_EQ(m[2].value, 0.0);
}

}  // namespace
}  // namespace orcamesh::scoring
