#include "orcamesh/trial/drone_setup.hpp"

#include <stdexcept>

#include <CLI/CLI.hpp>

#include "orcamesh/config/config.hpp"
#include "orcamesh/trial/experiment.hpp"

namespace orcamesh::trial {

world::Scenario load_trial_scenario(const std::string& path, std::size_t trial, bool* from_experiment,
                                    PipelineConfig* pipeline) {
  const config::Node root = config::Node::load_file(path);
  if (from_experiment) *from_experiment = root.has("experiment");
  if (root.has("experiment")) {
    const ExperimentSpec spec = load_experiment_file(path);
    if (trial >= spec.trials) {
      throw std::invalid_argument(path + ": trial " + std::to_string(trial) + " out of range (the experiment has " +
                                  std::to_string(spec.trials) + " trials)");
    }
    if (pipeline) *pipeline = spec.pipeline;
    return trial_scenario(spec, trial);
  }
  if (trial != 0) {
    throw std::invalid_argument(path + ": a scenario file has a single trial, got trial " + std::to_string(trial));
  }
  return world::load_scenario_file(path);
}

DroneSetup load_drone_setup(const std::string& path, const std::string& drone, std::size_t trial) {
  DroneSetup setup;
  setup.source = path;
  setup.trial = trial;
  setup.scenario = load_trial_scenario(path, trial, &setup.from_experiment, &setup.pipeline);
  try {
    setup.drone_index = setup.scenario.index_of(drone);
  } catch (const std::out_of_range&) {
    throw std::invalid_argument(path + ": no drone named '" + drone + "' in the scenario");
  }
  setup.params = make_pipeline_params(setup.scenario, setup.drone_index, setup.pipeline);
  return setup;
}

void DroneSetupOptions::add_to(CLI::App& app) {
  app.add_option("--scenario", path_, "scenario or experiment YAML (deploy/scenarios/...)")->required();
  app.add_option("--trial", trial_, "trial index of an experiment file (0 for a scenario)");
}

}  // namespace orcamesh::trial
