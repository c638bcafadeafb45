#pragma once
// A batch of an experiment flown through the mesh of processes, read back from its run folder
// and scored by exactly the code that scores an in-process batch (scoring::score_trial with the
// experiment's scoring.outcome, tabulate_batch, then report.hpp's write_report), so a mesh
// batch and an in-process batch of the same trials give files of the same shape to compare.
//
// Run folder, as deploy/run-experiment-mesh.sh writes it (one sub-folder per trial flown):
//   RUN/trial_<K>/trial.txt       key=value lines, at least
//                                   trial=K          index in the experiment
//                                   status=ok|failed failed: the trial did not run to its end
//                                   reason=...       why it failed (sim crash, timeout, ...)
//                                   wall_s=...       wall time of the trial, start-up included
//                                 optional: experiment=NAME (must be the spec's name), seed=S
//                                 (must be first_seed + K), anything else is ignored
//   RUN/trial_<K>/db/*.db         the ground-truth logger's database of that trial (exactly one)
//   RUN/trial_<K>/world/sim.log   the simulator's output; its "collision A B start_s=..
//                                 end_s=.. max_depth_m=.." lines are the simulator's own
//                                 contact report (TrialResult::world_collisions)
//
// Times: the mesh stamps samples with wall-clock time; the record is shifted so that t = 0 at
// the first motion-capture frame the logger recorded (the in-process runner's t = 0 is the
// world's start, 0.01 s before its first frame; the two time axes agree to the logger's start-up).

#include <string>

#include "orcamesh/trial/batch.hpp"
#include "orcamesh/trial/experiment.hpp"

namespace orcamesh::trial {

/// Trial K of a mesh batch from its folder. Never throws for a bad trial: the result's `error`
/// says why it is not scored (trial.txt says failed or is missing, no or several databases,
/// unreadable database, a drone of the scenario without motion capture, scoring threw).
/// stats: simulated_s = truth time span, wall_s from trial.txt, detections = the logger's
/// accepted detection rows, frames = 0 (not logged). Throws std::runtime_error only when
/// trial.txt names another experiment (a run folder of a different batch).
TrialResult load_mesh_trial(const ExperimentSpec& spec, const std::string& trial_dir);

/// Every trial_* folder of `run_dir`, in trial order, scored and tabulated (tabulate_batch);
/// mode = BatchMode::Mesh, wall_time_s = sum of the trials' wall_s. Throws std::runtime_error
/// when run_dir holds no trial folder or two folders claim the same trial.
BatchResult load_mesh_batch(const ExperimentSpec& spec, const std::string& run_dir);

}  // namespace orcamesh::trial
