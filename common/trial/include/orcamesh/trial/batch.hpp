#pragma once
// A batch of trials spread over a pool of std::threads, with a progress bar, and the scored
// results in trial order (so the same seeds give the same table whatever the thread count).

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "orcamesh/scoring/scoring.hpp"
#include "orcamesh/trial/digest.hpp"
#include "orcamesh/trial/experiment.hpp"
#include "orcamesh/trial/runner.hpp"

namespace orcamesh::trial {

struct BatchOptions {
  /// Worker threads, >= 1; 0 = std::thread::hardware_concurrency().
  std::size_t threads = 0;
  /// Run only the first `limit` trials of the experiment (0 = all).
  std::size_t limit = 0;
  /// When not empty: run exactly these trial indices (each < spec.trials), in this order, and
  /// ignore `limit` (e.g. the trials a mesh batch flew, to compare them in process).
  std::vector<std::size_t> trial_indices;
  /// Progress bar on this stream (nullptr: none). Redrawn in place with '\r'.
  std::ostream* progress = nullptr;
};

/// How a batch's trials were flown: in this process (run_batch) or through the mesh of
/// processes (deploy/run-experiment-mesh.sh, read back by load_mesh_batch in mesh_logs.hpp).
enum class BatchMode { InProcess, Mesh };
const char* to_string(BatchMode m);  ///< "in process" | "through the mesh"

struct BatchResult {
  ExperimentSpec spec;
  BatchMode mode = BatchMode::InProcess;
  /// In trial order; trials[i].index is the trial's index in the experiment (i for a batch of
  /// the first N trials).
  std::vector<TrialResult> trials;
  /// One per trial, parallel to `trials` (a failed trial's is empty): what the report needs
  /// of each record (digest.hpp). A batch merged from shards has digests and no records.
  std::vector<TrialDigest> digests;
  std::vector<scoring::PairOutcome> pairs;    ///< every pair of every trial, trial order
  scoring::OutcomeTable table;                ///< over `pairs` of trials that ran
  scoring::EstimateErrorReport error;         ///< every estimate of every trial
  std::size_t failed = 0;                     ///< trials that threw (TrialResult::error)
  double wall_time_s = 0.0;                   ///< measured with steady_clock (reporting only);
                                              ///< merged from shards: the shards' sum
  std::size_t shards = 1;                     ///< the batch was run as this many shards (shard.hpp)
  double simulated_time_s = 0.0;              ///< sum over trials
};

/// Runs trial k = 0 .. n-1 of the experiment (or options.trial_indices; each one
/// run_trial(trial_scenario(spec, k))) on the pool, then scores them. A trial that throws is
/// recorded with its error, not fatal. Throws std::out_of_range for a trial index >= spec.trials.
BatchResult run_batch(const ExperimentSpec& spec, const BatchOptions& options = {});

/// Fills batch.digests from the trials' records (digest_trial), then tabulate_digests; used by
/// run_batch and by the mesh batch reader, so both are tabulated by the same code.
void tabulate_batch(BatchResult& batch);

/// Fills batch.pairs, table, error, failed and simulated_time_s from batch.trials and
/// batch.digests (trials with an error are counted as failed and left out of the table). Also
/// how a batch merged from shards is tabulated. Throws std::invalid_argument when digests and
/// trials differ in number.
void tabulate_digests(BatchResult& batch);

/// A text progress bar: "[#####.....]  54/108 trials  1m02s elapsed  ~53s left".
/// Thread-safe: workers call advance(); it redraws at most every 200 ms and at the end.
class ProgressBar {
 public:
  ProgressBar(std::ostream* out, std::size_t total, std::string label);
  void advance();
  void finish();

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace orcamesh::trial
