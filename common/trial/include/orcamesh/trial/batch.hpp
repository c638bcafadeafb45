#pragma once
// A batch of trials spread over a pool of std::threads, with a progress bar, and the scored
// results in trial order (so the same seeds give the same table whatever the thread count).

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "orcamesh/scoring/scoring.hpp"
#include "orcamesh/trial/experiment.hpp"
#include "orcamesh/trial/runner.hpp"

namespace orcamesh::trial {

struct BatchOptions {
  /// Worker threads, >= 1; 0 = std::thread::hardware_concurrency().
  std::size_t threads = 0;
  /// Run only the first `limit` trials of the experiment (0 = all).
  std::size_t limit = 0;
  /// Progress bar on this stream (nullptr: none). Redrawn in place with '\r'.
  std::ostream* progress = nullptr;
};

struct BatchResult {
  ExperimentSpec spec;
  std::vector<TrialResult> trials;            ///< index k = trial k
  std::vector<scoring::PairOutcome> pairs;    ///< every pair of every trial, trial order
  scoring::OutcomeTable table;                ///< over `pairs` of trials that ran
  scoring::EstimateErrorReport error;         ///< every estimate of every trial
  std::size_t failed = 0;                     ///< trials that threw (TrialResult::error)
  double wall_time_s = 0.0;                   ///< measured with steady_clock (reporting only)
  double simulated_time_s = 0.0;              ///< sum over trials
};

/// Runs trial k = 0 .. n-1 of the experiment (each one run_trial(trial_scenario(spec, k))) on
/// the pool, then scores them. A trial that throws is recorded with its error, not fatal.
BatchResult run_batch(const ExperimentSpec& spec, const BatchOptions& options = {});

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
