#pragma once
// One trial, in process, on simulated time: the world (dynamics, cameras, odometry, motion
// capture, pilots) and one DroneControlPath per drone (the detector, estimator and avoidance
// nodes the mesh's services run), wired as the mesh wires the services, with no DDS. Faster than real time; deterministic for
// the scenario (its seed) and the pipeline configuration.
//
// Within one physics step of the world (at time t):
//   1. world.step(1 / physics_rate_hz): dynamics; sensor ticks due at the new time.
//   2. motion capture tick  -> truth recorded (never shown to a drone).
//   3. odometry tick        -> each drone's DroneControlPath::odometry (queued for delivery).
//   4. motion capture frame -> each pilot's world::PilotNode (the node orcamesh_pilot runs): a
//      frame on the grid of preferred_rate_hz world time from the first frame on gives the
//      pilot's preferred velocity, queued.
//   5. camera tick          -> world.render_camera -> DroneControlPath::image, queued.
//   6. per drone: DroneControlPath::run_until(t) delivers every sample due by t to its node
//      (detector, estimator, avoidance: the mesh services' nodes) at its arrival time, after
//      the mesh's modelled delivery (delivery.hpp); the commands that reached the vehicle are
//      handed to the world (world.set_command, stamped with their data's measurement time).
// A non-cooperative drone (DroneSpec::cooperative == false) runs no pipeline: its pilot's
// velocity goes to the vehicle unchanged, and it never sees (tracks) anybody.

#include <cstdint>
#include <string>
#include <vector>

#include "orcamesh/scoring/scoring.hpp"
#include "orcamesh/trial/delivery.hpp"
#include "orcamesh/trial/pipeline.hpp"
#include "orcamesh/world/scenario.hpp"
#include "orcamesh/world/world.hpp"

namespace orcamesh::trial {

struct TrialOptions {
  PipelineConfig pipeline;
  /// The mesh's delivery between a drone's processes, as modelled (defaults: measured).
  DeliveryParams delivery;
  scoring::OutcomeParams outcome;  ///< for TrialResult::pairs
  /// Rate of the pilots' preferred velocity (Hz), (0, 1000]; the mesh's pilot publishes at
  /// 20 Hz (orcamesh_pilot --rate default), and so does the runner by default.
  double preferred_rate_hz = 20.0;
  /// Stop early once every pair is past its closest approach by this many seconds and farther
  /// apart than stop_distance_m (0: run the scenario's full duration).
  double stop_after_pass_s = 0.0;
  double stop_distance_m = 3.0;
  void validate() const;
};

struct TrialStats {
  std::uint64_t frames = 0;        ///< images rendered and detected
  std::uint64_t detections = 0;    ///< tags detected (all drones)
  std::uint64_t commands = 0;      ///< commands handed to the world
  std::uint64_t late_commands = 0; ///< of those, after their actuation time (World::late_commands)
  std::uint64_t physics_steps = 0;
  double simulated_s = 0.0;
  double wall_s = 0.0;             ///< steady_clock, for reporting only
  /// Thread CPU time (s) in the drones' control paths (every rig camera's detector, the
  /// estimator and the avoidance nodes: what a drone runs on board), and in rendering the
  /// cameras (the simulator's). For reporting only (tools/sensing_cpu).
  double onboard_cpu_s = 0.0;
  double render_cpu_s = 0.0;
};

struct TrialResult {
  std::size_t index = 0;
  std::uint64_t seed = 0;
  scoring::TrialRecord record;
  std::vector<scoring::PairOutcome> pairs;
  std::vector<world::CollisionEvent> world_collisions;  ///< the simulator's own contact report
  TrialStats stats;
  std::string error;  ///< non-empty when the trial threw (record is then partial)
};

/// Runs one trial of `scenario` (its seed drives the world; the pipeline has no randomness).
/// Throws std::invalid_argument for a bad scenario or options.
TrialResult run_trial(const world::Scenario& scenario, const TrialOptions& options);

}  // namespace orcamesh::trial
