#pragma once
// An experiment: a batch of seeded trials of one scenario, and how they are scored.
//
// Experiment file (YAML, strict: unknown keys fail naming the key), e.g.
// deploy/scenarios/experiments/table1_head_on.yaml:
//
//   experiment:
//     name: table1_head_on        # names the output files
//     kind: head_on               # head_on | noncooperative | error_vs_distance (report shape)
//     scenario: ../head_on.yaml   # world scenario file (common/world format), relative to here
//     trials: 108                 # >= 1
//     first_seed: 1               # trial k (0-based) runs with seed first_seed + k
//     start_offset_sigma_m: [0.0, 0.1, 0.05]  # per-trial random start offset of every drone
//                                 # (world x, y, z; Gaussian sigma, m, each in [0, 5]): the
//                                 # operators never line up exactly
//     speed_sigma_mps: 0.05       # per-trial random change of every straight/malicious pilot's
//                                 # cruise speed (Gaussian sigma, m/s, [0, 2]); kept >= 0.1 m/s
//     duration_s: 14              # optional: overrides the scenario's duration (0, 1e4]
//     stop_after_pass_s: 1.5      # optional: end a trial this long after every pair's closest
//                                 # approach once they are > 3 m apart (0: full duration)
//     geometry: crossing_90       # optional: the geometry's name in the suite's table (default:
//                                 # the name), so that twins of one geometry share a row group
//   sensing: ../sensing/front_sides.yaml  # optional: a sensing option (below), relative to here
//   traffic:                      # optional: random traffic in a box (TrafficSpec below)
//     box_min_m: [-4, -4, 1.6]
//     box_max_m: [4, 4, 2.4]
//     min_start_separation_m: 1.5
//     min_path_m: 5.0
//     speed_mps: [0.5, 1.0]
//   pipeline: {...}               # optional: drone::PipelineConfig keys (drone/pipeline_config.hpp)
//   delivery: {...}               # optional, in process only: the modelled delivery between a
//                                 # drone's processes (trial/delivery.hpp: image, detections,
//                                 # states, command, odometry, preferred: {latency_s, jitter_s};
//                                 # detect_s); defaults measured on the mesh
//   scoring:
//     outcome: {min_measured_estimates: 3, u_active_mps: 0.05, min_cosine: 0.0,
//               min_dance_duration_s: 0.2, max_hold_s: 0.15, test: full_dot}
//     error_bins: {min_distance_m: 0.0, bin_width_m: 0.5, bin_count: 16, include_coasting: false}
//
// A sensing option (deploy/scenarios/sensing/*.yaml), what a drone carries to see the others:
//   name: front_sides             # its label in output names and the suite's table, [a-z0-9_]
//   rig: [...]                    # optional: every drone's camera rig (common/world rig.hpp);
//                                 # absent: the paper's forward camera (the `camera:` section)
//   active_yaw: true              # optional (default false): the gaze turns the heading
//                                 # (common/avoidance gaze.hpp)
//   avoid_in_plane: true          # optional: the pipeline's avoid_in_plane (drone/
//                                 # pipeline_config.hpp), for cameras that lose drones above
//                                 # and below; absent: the pipeline's own setting stays
//   tag_normal_placement: true    # optional: the pipeline's tag_normal_placement (a seen drone
//                                 # placed behind each tag along the tag's normal); likewise
//   active_yaw_image_blindness: true  # optional: the pipeline's active_yaw_image_blindness (the
//                                 # gaze passes over cameras blind by their images); likewise
// It replaces the scenario's rig and the pipeline's active_yaw, whatever they were.
//
// Seeds: the variation of trial k is drawn from a generator seeded with its own seed only, and
// the scenario's seed becomes that seed, so a trial is reproducible alone and a batch gives the
// same table whatever the number of threads.

#include <cstdint>
#include <optional>
#include <string>

#include "orcamesh/scoring/scoring.hpp"
#include "orcamesh/drone/pipeline_config.hpp"
#include "orcamesh/trial/delivery.hpp"
#include "orcamesh/world/scenario.hpp"

namespace orcamesh::config {
class Node;
}

namespace orcamesh::trial {

enum class ExperimentKind { HeadOn, NonCooperative, ErrorVsDistance };
const char* to_string(ExperimentKind k);

/// Random traffic in a box: trial k places every drone of the scenario at a start drawn
/// uniformly in the box, at least `min_start_separation_m` from every other drone's start, and
/// flies it straight (its pilot becomes a straight pilot, heading and camera along its course)
/// towards a goal drawn uniformly in the box at least `min_path_m` away horizontally, at a speed
/// drawn uniformly in [speed_min, speed_max], holding its start altitude. The drones' names,
/// tags, cooperation and the pilots' human parameters stay the scenario's. The draw replaces
/// start_offset_sigma_m and speed_sigma_mps, and comes from its own stream of the trial seed.
struct TrafficSpec {
  bool enabled = false;
  world::Vec3 box_min_m{-4.0, -4.0, 1.6};
  world::Vec3 box_max_m{4.0, 4.0, 2.4};
  double min_start_separation_m = 1.5;  ///< (0, 20]
  double min_path_m = 5.0;              ///< [0, 100], and reachable in the box
  double speed_min_mps = 0.5;           ///< [0.1, 5]
  double speed_max_mps = 1.0;           ///< [speed_min, 5]
  /// Throws std::invalid_argument naming "traffic.<field>".
  void validate(std::size_t drones) const;
};

/// A sensing option, as loaded (above).
struct SensingOption {
  std::string name = "paper";
  std::string path;                    ///< the file it came from ("" when built in code)
  std::vector<world::RigCamera> rig;   ///< empty: the paper's forward camera
  bool active_yaw = false;
  std::optional<bool> avoid_in_plane;  ///< set: replaces the pipeline's avoid_in_plane
  std::optional<bool> avoid_in_plane_always;  ///< set: replaces the pipeline's avoid_in_plane_always
  std::optional<bool> tag_normal_placement;   ///< set: replaces the pipeline's tag_normal_placement
  std::optional<bool> active_yaw_image_blindness;  ///< set: replaces the pipeline's active_yaw_image_blindness
  /// Set: replace the pipeline's coasting_margin_sigmas / coasting_margin_max_m (the
  /// avoidance's growth of a coasting track, drone/pipeline_config.hpp), same ranges.
  std::optional<double> coasting_margin_sigmas;
  std::optional<double> coasting_margin_max_m;
  /// What the option sets in every drone's pipeline: active_yaw, and the keys above when set.
  void apply_to(drone::PipelineConfig& pipeline) const;
};
/// Reads a sensing file; rig cameras' unset keys take `camera`'s geometry. Throws
/// config::ConfigError naming the key.
SensingOption load_sensing_file(const std::string& path, const world::CameraParams& camera);

struct ExperimentSpec {
  std::string name = "experiment";
  ExperimentKind kind = ExperimentKind::HeadOn;
  std::string scenario_path;  ///< as resolved (absolute or relative to the working directory)
  world::Scenario scenario;   ///< the base scenario, loaded
  std::size_t trials = 1;
  std::uint64_t first_seed = 1;
  world::Vec3 start_offset_sigma_m = world::Vec3::Zero();
  double speed_sigma_mps = 0.0;
  double stop_after_pass_s = 0.0;
  /// The geometry's name in the suite's table (`geometry:`, default the file's name).
  std::string geometry;
  /// The sensing option applied (its `name:`) and its file; both "" when none was: the
  /// scenario's own rig and the pipeline's active_yaw are flown (sensing_label()).
  std::string sensing;
  std::string sensing_path;
  TrafficSpec traffic;
  drone::PipelineConfig pipeline;
  /// How the in-process runner models the mesh's delivery (`delivery:` section, delivery.hpp).
  DeliveryParams delivery;
  scoring::OutcomeParams outcome;
  scoring::ErrorBinParams error_bins;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Reads an experiment file; the scenario path is taken relative to the file's folder.
/// Throws config::ConfigError naming the key for any bad value or unknown key.
ExperimentSpec load_experiment_file(const std::string& path);
ExperimentSpec experiment_from_yaml(const config::Node& root, const std::string& base_dir);

/// Flies `spec` with another sensing option: every drone's rig and the pipeline's active_yaw
/// become the option's, `sensing` its name, and the name gains "-<option>" (so that the batch
/// writes its own folder). Throws std::invalid_argument when the rig is invalid for the scenario.
void apply_sensing(ExperimentSpec& spec, const SensingOption& option);
/// Flies `spec` with another passing rule; the name gains "-<rule>" (plain or keep_right).
void apply_passing_rule(ExperimentSpec& spec, avoidance::PassingRule rule);

/// The sensing's label in the suite's table: the sensing option's name, or without one "paper"
/// (the forward camera), the rig's camera names joined by '+', and "+active_yaw" when the gaze
/// turns the heading ("active_yaw" alone on the paper's camera).
std::string sensing_label(const ExperimentSpec& spec);
/// The avoidance's label in the suite's table: "plain" or "keep right".
std::string avoidance_label(const ExperimentSpec& spec);

/// The scenario of trial k: the base scenario with seed first_seed + k and that seed's
/// start offsets and pilot speeds. Throws std::out_of_range when k >= trials.
world::Scenario trial_scenario(const ExperimentSpec& spec, std::size_t k);

/// Trial k as the plain scenario file the mesh flies it from: trial_scenario(spec, k) with the
/// experiment's `pipeline:` section (drone::scenario_file_yaml). Every process of a mesh trial
/// reads it (the sim, pilots and logger as a world::Scenario, the drone services through
/// drone::load_drone_setup, which gives exactly the runner's make_pipeline_params of trial k).
/// Written by `orcamesh_experiments EXPERIMENT --write-trial K --out FILE`.
/// Throws std::out_of_range when k >= trials, std::runtime_error when the file cannot be written.
std::string trial_scenario_yaml(const ExperimentSpec& spec, std::size_t k);
void write_trial_scenario(const ExperimentSpec& spec, std::size_t k, const std::string& path);

}  // namespace orcamesh::trial
