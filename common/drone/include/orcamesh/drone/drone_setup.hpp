#pragma once
// What one drone's on-board services need to know, from the same file the trial runner reads,
// so the DDS mesh and the in-process runner run one drone with identical core parameters.
//
// `path` is either an experiment file (root key `experiment:`, see experiment.hpp) or a plain
// world scenario file (common/world format). For an experiment, trial k's scenario is used
// (trial_scenario(): its seed and start offsets) with the experiment's `pipeline:` section; for
// a scenario, the scenario as it is with PipelineConfig's defaults.

#include <cstddef>
#include <string>

#include "orcamesh/trial/pipeline.hpp"
#include "orcamesh/trial/pipeline_config.hpp"
#include "orcamesh/world/scenario.hpp"

namespace CLI {
class App;
}

namespace orcamesh::trial {

struct DroneSetup {
  std::string source;          ///< the file it came from
  bool from_experiment = false;
  std::size_t trial = 0;       ///< trial index used (0 for a scenario file)
  world::Scenario scenario;    ///< the (trial's) scenario
  PipelineConfig pipeline;
  std::size_t drone_index = 0; ///< index of `drone` in scenario.drones
  PipelineParams params;       ///< make_pipeline_params(scenario, drone_index, pipeline)
};

/// The scenario `path` names: trial `trial` of an experiment file (trial_scenario()), or a plain
/// scenario file (then trial must be 0). Sets *from_experiment / *pipeline when given.
/// Throws config::ConfigError for a bad file, std::invalid_argument for a bad trial.
world::Scenario load_trial_scenario(const std::string& path, std::size_t trial, bool* from_experiment = nullptr,
                                    PipelineConfig* pipeline = nullptr);

/// Throws config::ConfigError naming the key for a bad file, std::invalid_argument when `drone`
/// is not in the scenario or `trial` is out of range (or non-zero for a scenario file).
DroneSetup load_drone_setup(const std::string& path, const std::string& drone, std::size_t trial = 0);

/// The drone services' standard options: --scenario FILE (required) and --trial K.
///   DroneSetupOptions setup_options;
///   setup_options.add_to(app);           // before CLI11_PARSE
///   DroneSetup setup = setup_options.load(drone);
class DroneSetupOptions {
 public:
  void add_to(CLI::App& app);
  /// load_drone_setup(--scenario, drone, --trial); throws as it does.
  DroneSetup load(const std::string& drone) const { return load_drone_setup(path_, drone, trial_); }

 private:
  std::string path_;
  std::size_t trial_ = 0;
};

}  // namespace orcamesh::trial
