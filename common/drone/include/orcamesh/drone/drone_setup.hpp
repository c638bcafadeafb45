#pragma once
// What one drone's on-board services need to know, read from a plain scenario file: the world
// scenario (common/world format) with an optional `pipeline:` section (PipelineConfig keys,
// pipeline_config.hpp; its defaults when absent). The in-process trial runner builds its cores
// from the same make_pipeline_params, so the DDS mesh and the runner fly one drone with
// identical core parameters.
//
// An experiment's trial k becomes such a file with `orcamesh_experiments EXPERIMENT
// --write-trial K --out FILE` (trial::write_trial_scenario: trial k's seed, start offsets and
// pilot speeds, and the experiment's pipeline section); the drone services never read
// experiment files (an experiment file is refused, naming that command).
//
// Encode and decode side by side: scenario_file_yaml() writes what drone_setup_from_yaml() reads.

#include <cstddef>
#include <string>

#include "orcamesh/drone/pipeline_config.hpp"
#include "orcamesh/drone/pipeline_params.hpp"
#include "orcamesh/world/scenario.hpp"

namespace CLI {
class App;
}

namespace orcamesh::config {
class Node;
}

namespace orcamesh::drone {

struct DroneSetup {
  std::string source;          ///< the file (or text source) it came from
  world::Scenario scenario;    ///< the scenario as the world flies it
  PipelineConfig pipeline;     ///< the file's `pipeline:` section (defaults when absent)
  std::size_t drone_index = 0; ///< index of the drone in scenario.drones
  PipelineParams params;       ///< make_pipeline_params(scenario, drone_index, pipeline)
};

/// Reads a plain scenario with an optional `pipeline:` section for drone `drone`. Strict: an
/// unknown key anywhere (in the pipeline section too) throws config::ConfigError naming it, as
/// does an experiment file; throws std::invalid_argument when `drone` is not in the scenario.
DroneSetup drone_setup_from_yaml(const config::Node& root, const std::string& drone);
DroneSetup load_drone_setup(const std::string& path, const std::string& drone);

/// The plain scenario file text for `scenario` and `pipeline` (world::scenario_to_yaml plus a
/// `pipeline:` section, pipeline_config_to_yaml): drone_setup_from_yaml of it gives back an
/// equal scenario, pipeline and so equal params. Throws std::invalid_argument for invalid inputs.
std::string scenario_file_yaml(const world::Scenario& scenario, const PipelineConfig& pipeline);

/// The drone services' standard option: --scenario FILE (required).
///   DroneSetupOptions setup_options;
///   setup_options.add_to(app);           // before CLI11_PARSE
///   DroneSetup setup = setup_options.load(drone);
class DroneSetupOptions {
 public:
  void add_to(CLI::App& app);
  /// load_drone_setup(--scenario, drone); throws as it does.
  DroneSetup load(const std::string& drone) const { return load_drone_setup(path_, drone); }

 private:
  std::string path_;
};

}  // namespace orcamesh::drone
