#pragma once
// What a batch's report needs from one trial's record beyond its pairs and stats, kept apart
// from the record: a batch merged from shards (shard.hpp) carries no records, only digests, and
// is tabulated and reported by the same code as a batch run whole (batch.hpp tabulate_digests,
// report.hpp), so the two give the same figures.

#include <string>
#include <utility>
#include <vector>

#include "orcamesh/scoring/scoring.hpp"
#include "orcamesh/trial/experiment.hpp"
#include "orcamesh/trial/runner.hpp"

namespace orcamesh::trial {

/// One correction of a noncooperative trial's cooperative drone for the other (convergence.csv).
struct ConvergenceRow {
  double t_s = 0.0;                  ///< the correction's stamp (s, the trial's clock)
  double u_norm_mps = 0.0;           ///< |u| of the ORCA correction (m/s)
  bool in_velocity_obstacle = false;
  double correction_norm_mps = 0.0;  ///< |v_cmd - v_pref| of the decision at that stamp, 0 when none (m/s)
};

/// What the avoidance cost one drone's pilot in a trial, from its decisions (commanded against
/// preferred velocity, each held until the next decision, at most 0.2 s), while the pilot asked
/// to move (|v_pref| > 0.05 m/s). With u the pilot's direction:
///   time_lost_s = integral of (1 - v_cmd . u / |v_pref|) dt: the time the pilot's own speed
///                 would need for the distance not made good along its line (s);
///   detour_m    = the largest |integral of (v_cmd - (v_cmd . u) u) dt|: how far the commands
///                 took the drone off its pilot's line, sideways or in height (m).
/// Commanded, not flown: the vehicle's lag is the same with or without avoidance, so it is left
/// out. A drone that never deviates costs 0 and 0.
struct PilotCost {
  std::string drone;
  double detour_m = 0.0;
  double time_lost_s = 0.0;
};
PilotCost pilot_cost(const scoring::DroneRecord& drone);

struct TrialDigest {
  /// The trial's estimates matched to truth (samples and counters; bins left empty): the
  /// batch's error report is these, concatenated in trial order and binned.
  scoring::EstimateErrorReport error;
  /// Noncooperative kind only (else defaults): the cooperative drone's halving fit of its
  /// corrections for the other (floor 0.02 m/s), its control period (median spacing of its
  /// decisions, s) and its corrections.
  scoring::HalvingFit convergence_fit;
  double control_period_s = 0.0;
  std::vector<ConvergenceRow> convergence;
  /// Every drone that made decisions (non-cooperative drones cost 0), in drone order.
  std::vector<PilotCost> pilot_costs;
};

/// The digest of a trial that ran (trial.error empty) from its record.
TrialDigest digest_trial(const ExperimentSpec& spec, const TrialResult& trial);

/// The cooperative and the non-cooperative drone of a noncooperative experiment (the first
/// cooperative drone of the scenario, then the first other one); empty names when missing.
std::pair<std::string, std::string> noncooperative_pair(const ExperimentSpec& spec);

/// Median spacing of a drone's decisions (s): its control period; 0 with fewer than two.
double median_control_period(const scoring::DroneRecord& drone);

}  // namespace orcamesh::trial
