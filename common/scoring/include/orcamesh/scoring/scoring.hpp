#pragma once
// Trial scoring: the paper's measurements, as pure functions over recorded time series.
//
// Conroy, Bareiss, Beall, van den Berg, "3-D Reciprocal Collision Avoidance on Physical
// Quadrotor Helicopters with On-Board Sensing for Relative Positioning" (../shared/paper/)
// measures three things, each reproduced here:
//
//  1. Estimate error vs distance (its Fig. "KfError"): the on-board relative-position
//     estimate against motion capture, as the true distance shrinks. The paper reports a
//     standard deviation growing with distance and an UNDERESTIMATED distance whose bias grows
//     with distance. score_estimate_error() bins errors by true distance.
//  2. Per-trial outcome (its Table I): collision, reciprocal dance, one / both
//     non-cooperative, smooth avoidance. score_pair() applies the rules below.
//  3. Non-cooperative convergence (its Sec. III-B): against a non-cooperative agent the ORCA
//     correction halves every control cycle, |u|(t) ~ 2^(-t/Δt). fit_halving() fits that law.
//
// Everything is driven by sample stamps; no wall clock, no logging, no DDS.
//
// ## Outcome rules (score_pair), for an ordered pair of drones (a, b)
//
// Truth first (motion capture, never what a drone believed):
//  - Contact: the bodies are z-aligned ellipsoids; they touch when the centre offset lies
//    inside their Minkowski bound M = geometry::minkowski_bound(shape_a, shape_b), i.e. the
//    normalised distance n = geometry::normalized_distance(p_b - p_a, M) < 1. Between two
//    motion-capture samples both trajectories are taken as linear, so n^2 is a quadratic in t
//    on each interval and its exact minimum is found (a contact shorter than the 10 ms
//    motion-capture period is not missed). Collision depth is radial: the distance from the
//    offset to M's surface along the offset direction, |d| (1/n - 1) (for spheres: R - |d|).
//  - Smallest separation: the minimum centre distance and the minimum normalised distance
//    (n = 1 is contact; the paper's "slightly larger bounding radius" shows as n_min > 1).
//
// Cooperation ("a drone never tracked the other", the paper's non-cooperative case: without
// tracking the Kalman filter has no estimate, ORCA builds no velocity obstacle, the drone
// flies its pilot's line):
//  - Drone a tracked b when a has at least `min_measured_estimates` measured estimates of b
//    (default 3: one spurious detection, or a track born and immediately lost, does not make a
//    drone cooperative; three frames is 0.1 s at the paper's 30 Hz camera).
//  - Neither tracked the other: BothNonCooperative. Exactly one: OneNonCooperative.
//
// Reciprocal dance (both tracked), the paper's Sec. III-C: with symmetric sensing
// u_a = -u_b, so u_a·u_b < 0 always; sensing asymmetry that puts the two sensed relative
// velocities on opposite sides of the velocity obstacle's centre line makes both drones pick
// the same true side, u_a·u_b > 0, and they are anew on a collision course.
//  - u_a and u_b are each drone's ORCA correction for the other, read as Correction::push_mps
//    (series.hpp): the change the other's half-space forces on the pilot's velocity, along
//    its outward normal. The raw u of the solver flips into the obstacle once the lagging
//    vehicle has left it while the half-space still binds; push keeps the side. With the
//    paper's instantaneous dynamics (v = v_pref each cycle) push = u/2, the same direction.
//    Each is in its drone's own world-aligned axes, which equal world axes up to the drone's
//    heading error (a few degrees from the on-board attitude), so the sign of the dot
//    product is the sign in truth ("the same TRUE side") unless the corrections are nearly
//    orthogonal; `min_cosine` guards that margin.
//  - Both drones' corrections are resampled on the union of their stamps by holding each
//    drone's latest correction for at most `max_hold_s` (a drone whose avoidance stopped
//    publishing is not "avoiding"). At a time both are AVOIDING when |u_a| >= u_active_mps and
//    |u_b| >= u_active_mps (below that, the correction is estimate noise, not a manoeuvre).
//  - A time is "same side" when both avoid and u_a·u_b > min_cosine |u_a| |u_b|
//    (DanceTest::FullDot, the paper's criterion), or, with DanceTest::Lateral, the same
//    test on the parts of u_a, u_b perpendicular to the true line of sight: the part along the
//    line of sight slows both drones in opposite directions in every encounter and only dilutes
//    the side choice (offered as an alternative, not the default).
//  - Dance when a run of consecutive same-side times lasts at least `min_dance_duration_s`
//    (default 0.2 s, six camera frames: a single-sample coincidence is noise, not a dance).
//    The run's duration is from its first sample to the first sample after it (or its last
//    sample at the end of the series); durations within 1e-9 s of the minimum count (stamps
//    such as k/30 s are not exact in binary).
//  - Otherwise the pair is Smooth (both tracked, no dance). `avoided` says whether both ever
//    avoided at the same time (a pair that never needed to manoeuvre is still Smooth).
// Collision is reported beside the outcome, not as an outcome: the paper's Table I counts
// collisions per behaviour.
//
// ## Estimate error (score_estimate_error)
// For each estimate of drone a about drone b at stamp t with both truths defined at t:
// e = p_est - (p_b(t) - p_a(t)), binned by the true distance |p_true|. Per bin: the mean of the
// signed line-of-sight error e·p_true/|p_true| (negative = distance underestimated, the
// paper's observation) and its standard deviation; the mean error vector and its norm (the
// bias as a vector); the mean of |e|; the total standard deviation sqrt(E|e - mean e|^2).
// Estimates outside the truth's time span are counted (`outside_truth`) and skipped; coasting
// estimates (measured == false) are skipped unless include_coasting.
//
// ## Halving fit (fit_halving)
// Least squares of log2 |u| = log2 A - (t - t0)/T on the samples from the peak of |u| on,
// while |u| >= floor_mps; T is the fitted halving time, to be compared with the control
// period Δt of the paper's law 2^(-t/Δt). r2 is the coefficient of determination of the log fit.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "orcamesh/scoring/series.hpp"

namespace orcamesh::scoring {

// ---------------------------------------------------------------------------------------------
// Estimate error vs distance

struct ErrorBinParams {
  double min_distance_m = 0.0;  ///< lower edge of the first bin, >= 0
  double bin_width_m = 0.5;     ///< > 0
  std::size_t bin_count = 16;   ///< >= 1; distances beyond the last edge are counted, not binned
  bool include_coasting = false;
  void validate() const;        ///< throws std::invalid_argument naming the field
};

struct ErrorBin {
  double lo_m = 0.0, hi_m = 0.0;  ///< [lo, hi) of the true distance
  std::size_t count = 0;
  double mean_los_m = 0.0;       ///< mean signed line-of-sight error (< 0: underestimated)
  double std_los_m = 0.0;        ///< standard deviation of the line-of-sight error
  Vec3 mean_error_m = Vec3::Zero();
  double bias_norm_m = 0.0;      ///< |mean error vector|
  double mean_norm_m = 0.0;      ///< mean |e|
  double std_total_m = 0.0;      ///< sqrt(E|e - mean e|^2)
};

/// One matched estimate (kept so figures and CSVs can show the raw cloud).
struct ErrorSample {
  std::string observer, target;
  double stamp_s = 0.0;
  double true_distance_m = 0.0;
  double los_error_m = 0.0;
  Vec3 error_m = Vec3::Zero();
};

struct EstimateErrorReport {
  std::vector<ErrorBin> bins;
  std::vector<ErrorSample> samples;
  std::size_t used = 0;            ///< estimates matched and binned
  std::size_t outside_truth = 0;   ///< no truth at the stamp (either drone)
  std::size_t beyond_bins = 0;     ///< true distance outside [min, min + count * width)
  std::size_t coasting_skipped = 0;
  std::size_t non_finite = 0;      ///< estimates with NaN/inf, dropped
  std::size_t unknown_target = 0;  ///< target not a drone of the trial
};

/// Every estimate of every drone about every other drone of the trial(s): matched to truth in
/// trial, drone and stamp order into `samples`, then binned by bin_estimate_errors.
EstimateErrorReport score_estimate_error(const std::vector<TrialRecord>& trials, const ErrorBinParams& params);

/// The bin of a true distance (m): [min + k width, min + (k + 1) width), k < bin_count; nullopt
/// beyond the bins, below 1e-9 m or not finite.
std::optional<std::size_t> error_bin_of(double true_distance_m, const ErrorBinParams& params);

/// Recomputes rep.bins from rep.samples alone, summing in the samples' order (counters are left
/// as they are). score_estimate_error ends with it, so the samples of several trials,
/// concatenated in trial order (a batch merged from shards), bin to exactly the same figures as
/// one call over those trials. Throws std::invalid_argument for a sample outside the bins.
void bin_estimate_errors(EstimateErrorReport& rep, const ErrorBinParams& params);

// ---------------------------------------------------------------------------------------------
// Per trial: truth separation and collision

struct SeparationReport {
  bool collision = false;
  double first_contact_s = 0.0;      ///< valid when collision
  double max_depth_m = 0.0;          ///< radial depth at the deepest point (0 without collision)
  double max_depth_s = 0.0;
  double contact_duration_s = 0.0;   ///< time with n < 1 (linear interpolation between samples)
  double min_center_distance_m = 0.0;
  double min_center_distance_s = 0.0;
  double min_normalized_distance = 0.0;  ///< n_min: 1 is contact
  double min_normalized_distance_s = 0.0;
  std::size_t samples = 0;           ///< truth samples of a with b's truth defined
};

/// Truth separation of a and b over their common time span; throws std::invalid_argument when
/// the trajectories do not overlap in time.
SeparationReport score_separation(const DroneRecord& a, const DroneRecord& b);

// ---------------------------------------------------------------------------------------------
// Per trial: outcome

enum class Outcome { Smooth, ReciprocalDance, OneNonCooperative, BothNonCooperative };
const char* to_string(Outcome o);  ///< "smooth", "reciprocal_dance", ...

enum class DanceTest { FullDot, Lateral };

struct OutcomeParams {
  std::size_t min_measured_estimates = 3;  ///< >= 1
  double u_active_mps = 0.05;              ///< > 0: |u| at or above this is "avoiding"
  double min_cosine = 0.0;                 ///< in [0, 1): same side when cos(u_a, u_b) > this
  double min_dance_duration_s = 0.2;       ///< >= 0
  double max_hold_s = 0.15;                ///< > 0: a correction is held at most this long
  DanceTest test = DanceTest::FullDot;
  void validate() const;                   ///< throws std::invalid_argument naming the field
};

struct PairOutcome {
  std::string a, b;
  Outcome outcome = Outcome::Smooth;
  bool a_tracked_b = false, b_tracked_a = false;
  std::size_t a_measured = 0, b_measured = 0;  ///< measured estimates of the other
  bool avoided = false;              ///< both avoided at some common time
  double both_avoiding_s = 0.0;      ///< total time both avoided
  double same_side_s = 0.0;          ///< total time both avoided on the same side
  double longest_same_side_s = 0.0;  ///< longest same-side run
  double dance_start_s = 0.0;        ///< start of the longest run, valid when it is a dance
  double min_u_dot = 0.0;            ///< most negative normalised dot seen while both avoided
  double max_u_dot = 0.0;            ///< most positive one
  SeparationReport separation;
};

/// The outcome of the encounter of drones a and b (names in `trial`) under the rules above.
PairOutcome score_pair(const TrialRecord& trial, const std::string& a, const std::string& b,
                       const OutcomeParams& params);

/// Every unordered pair of the trial, in drone order.
std::vector<PairOutcome> score_trial(const TrialRecord& trial, const OutcomeParams& params);

/// Counts per outcome and collisions per outcome over many pair outcomes (Table I).
struct OutcomeTable {
  std::size_t total = 0;
  std::size_t count[4] = {0, 0, 0, 0};       ///< indexed by Outcome
  std::size_t collisions[4] = {0, 0, 0, 0};  ///< indexed by Outcome
  std::size_t total_collisions() const;
  double percent(Outcome o) const;           ///< 0 when total == 0
};
OutcomeTable tabulate(const std::vector<PairOutcome>& outcomes);

// ---------------------------------------------------------------------------------------------
// Non-cooperative convergence

struct TimedValue {
  double t_s = 0.0;
  double value = 0.0;
};

struct HalvingFit {
  bool ok = false;            ///< false when fewer than 3 usable samples or no decay
  std::size_t used = 0;
  double t0_s = 0.0;          ///< time of the peak (fit origin)
  double amplitude = 0.0;     ///< fitted |u| at t0
  double halving_time_s = 0.0;  ///< T in |u| = A 2^(-(t - t0)/T); inf when flat
  double r2 = 0.0;
};

/// Fits |u|(t) = A 2^(-(t - t0)/T) from the peak on, while value >= floor (> 0). Samples need
/// not be sorted; non-finite ones are dropped.
HalvingFit fit_halving(std::vector<TimedValue> magnitudes, double floor);

/// |u| of `observer`'s corrections for `target`, in stamp order; 0 where the drone was not in
/// the velocity obstacle (u is then a margin, not a correction).
std::vector<TimedValue> correction_magnitudes(const DroneRecord& observer, const std::string& target);

}  // namespace orcamesh::scoring
