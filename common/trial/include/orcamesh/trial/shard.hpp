#pragma once
// A batch split into shards and merged back: Monte Carlo at scale on several processes or
// machines (a Slurm array, deploy/slurm/), with the same figures as the batch run whole.
//
// Shard K of N (1 <= K <= N) of a batch of n trials (the experiment's trials, or the first
// --limit of them) runs the contiguous block of trials [floor((K-1) n / N), floor(K n / N)).
// It writes, in OUT/<name>.shards/K-of-N/, the report of its own trials (report.hpp, for a look
// at one shard) and `partial.tsv`, everything the batch's report needs of those trials:
//
//   orcamesh_partial <TAB> 1                      format version
//   experiment <TAB> NAME <TAB> FINGERPRINT       experiment_fingerprint: the files it was run from
//   shard <TAB> K <TAB> N <TAB> n                 n = trials of the whole batch
//   wall_s <TAB> S                                the shard's wall time
//   trial <TAB> index seed frames detections commands physics_steps simulated_s wall_s error
//   world_collision <TAB> index a b start_s end_s max_depth_m max_depth_time_s
//   pair <TAB> index a b outcome(int) and every other PairOutcome / SeparationReport field
//   error_counts <TAB> index used outside_truth beyond_bins coasting_skipped non_finite unknown_target
//   error_sample <TAB> index observer target stamp_s true_distance_m los_error_m ex ey ez
//   convergence_fit <TAB> index ok used t0_s amplitude halving_time_s r2 control_period_s
//   convergence <TAB> index t_s u_norm_mps in_velocity_obstacle correction_norm_mps
//   pilot_cost <TAB> index drone detour_m time_lost_s
//   end <TAB> L                                   L = lines before this one (a cut file fails)
//
// Every number is written with 17 significant digits, which read back to the same double, so
// the merged batch has bit for bit the pairs, stats and digests of the batch run whole, and is
// tabulated and reported by the same code (tabulate_digests, write_report): every figure of the
// report and the CSVs is the same; only measured wall times differ (the merged wall time is the
// shards' sum). The file is written to a temporary name and renamed, so a shard killed while
// writing leaves no partial.tsv and the merge names it as missing.

#include <cstddef>
#include <string>
#include <vector>

#include "orcamesh/trial/batch.hpp"
#include "orcamesh/trial/experiment.hpp"

namespace orcamesh::trial {

struct Shard {
  std::size_t index = 1;  ///< K, 1-based, <= count
  std::size_t count = 1;  ///< N >= 1
};

/// "K/N" with 1 <= K <= N <= 100000; throws std::invalid_argument saying what is wrong.
Shard parse_shard(const std::string& text);

/// The trial indices of shard K of N of a batch of n trials (ascending, contiguous; empty when
/// N > n leaves this shard nothing).
std::vector<std::size_t> shard_trials(std::size_t batch_trials, const Shard& shard);

/// The folder of shard K of N of experiment `name` under `out`: OUT/<name>.shards/K-of-N.
std::string shard_dir(const std::string& out, const std::string& name, const Shard& shard);

/// A hex FNV-1a 64 digest of the experiment file's, its scenario file's and its sensing file's bytes,
/// the name and the passing rule (command-line options change both): shards run
/// from different files refuse to merge. Throws std::runtime_error when a file cannot be read.
std::string experiment_fingerprint(const std::string& experiment_file, const ExperimentSpec& spec);

/// Writes `batch` (the shard's trials, as run_batch gave them) as dir/partial.tsv (format above).
/// Throws std::runtime_error when it cannot be written.
void write_partial(const BatchResult& batch, const Shard& shard, std::size_t batch_trials,
                   const std::string& fingerprint, const std::string& dir);

struct MergedBatch {
  BatchResult batch;                    ///< trials in index order, digests, no records; tabulated
  std::vector<std::string> trial_dirs;  ///< per trial: the shard folder it came from
};

/// Reads every shard folder OUT/<name>.shards/*-of-*/partial.tsv of spec.name and merges them.
/// Throws std::runtime_error naming the problem: no shard, shards of different N, batch sizes
/// or fingerprints (or another fingerprint than `fingerprint`), a shard missing or twice, a
/// shard whose trials are not its block, a malformed or cut file.
MergedBatch merge_shards(const ExperimentSpec& spec, const std::string& fingerprint, const std::string& out);

/// write_report of the merged batch into dir, plus the head-on trajectory files copied from the
/// shard that ran the trial (the first dance and the first smooth trial of the whole batch are
/// each the first of their shard). Returns the paths written.
std::vector<std::string> write_merged_report(const MergedBatch& merged, const std::string& dir);

}  // namespace orcamesh::trial
