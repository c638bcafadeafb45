#pragma once
// What an experiment batch writes: the paper's Table I beside ours (Markdown), the raw
// numbers (CSV), and the series the figures are drawn from (CSV, plotted by
// common/trial/tools/plot_experiments.py with matplotlib).
//
// Everything is written from the batch's pairs, stats and digests (digest.hpp), never from the
// trials' records, except the two trajectory files; so a batch merged from shards (shard.hpp)
// gives the same files as the batch run whole.
//
// Files in <dir> (all written by write_report; which depend on the experiment kind):
//   summary.md              every kind: set-up, counts, wall time, the kind's table
//   outcomes.csv            every kind: one row per pair per trial (scoring::PairOutcome); last
//                           column `mode`: in_process or mesh (BatchResult::mode)
//   error_bins.csv          every kind: estimate error per true-distance bin
//   pilot_cost.csv          every kind: each deciding drone's detour and time lost (digest.hpp)
//   error_samples.csv       error_vs_distance: every matched measured estimate
//   trajectory_dance.csv    head_on: truth (100 Hz) and corrections of the first dance trial
//   trajectory_smooth.csv   head_on: the same for the first smooth trial
//   convergence.csv         noncooperative: |u| and |v_cmd - v_pref| of the cooperative drone
//   convergence_fit.csv     noncooperative: fit_halving per trial and the control period

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "orcamesh/trial/batch.hpp"

namespace orcamesh::trial {

/// The paper's Table I (Conroy et al., 108 head-on trials).
struct PaperTable {
  static constexpr std::size_t total = 108;
  static constexpr std::size_t dance = 28, one_noncooperative = 6, both_noncooperative = 0, smooth = 74;
  static constexpr double dance_pct = 25.9, one_noncooperative_pct = 5.5, both_noncooperative_pct = 0.0,
                          smooth_pct = 68.5;
  static constexpr std::size_t collisions = 0;
};

/// Table I as Markdown: behaviour, our trials / % / collisions beside the paper's.
std::string table1_markdown(const BatchResult& batch);
/// Estimate error per bin as Markdown.
std::string error_bins_markdown(const scoring::EstimateErrorReport& report);
/// Whole summary of one batch (Markdown), headed by the experiment's name.
std::string summary_markdown(const BatchResult& batch);

/// Index of the first trial (in trial order) whose first pair has this outcome and no
/// collision; nullopt when none.
std::optional<std::size_t> first_trial_with(const BatchResult& batch, scoring::Outcome outcome);

/// Writes one trial's truth (100 Hz) and correction pushes as CSV (the trajectory_*.csv format);
/// returns the path.
std::string trajectory_csv_path_written(const TrialResult& trial, const std::string& path);

/// Writes every file listed above into dir (created when missing). Returns the paths written.
/// Throws std::runtime_error naming a file that cannot be written.
std::vector<std::string> write_report(const BatchResult& batch, const std::string& dir);

}  // namespace orcamesh::trial
