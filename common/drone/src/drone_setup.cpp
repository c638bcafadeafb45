#include "orcamesh/drone/drone_setup.hpp"

#include <sstream>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "orcamesh/config/config.hpp"

namespace orcamesh::drone {

DroneSetup drone_setup_from_yaml(const config::Node& root, const std::string& drone) {
  DroneSetup setup;
  setup.source = root.source();
  if (root.is_map() && !root.has("experiment")) {  // else the scenario reader says what it is
    if (const auto p = root.optional_child("pipeline")) {
      setup.pipeline = pipeline_config_from_yaml(*p);
      p->reject_unknown_keys();  // the world passes over this section: its keys are checked here
    }
  }
  setup.scenario = world::scenario_from_yaml(root);
  try {
    setup.drone_index = setup.scenario.index_of(drone);
  } catch (const std::out_of_range&) {
    throw std::invalid_argument(setup.source + ": no drone named '" + drone + "' in the scenario");
  }
  setup.params = make_pipeline_params(setup.scenario, setup.drone_index, setup.pipeline);
  return setup;
}

DroneSetup load_drone_setup(const std::string& path, const std::string& drone) {
  return drone_setup_from_yaml(config::Node::load_file(path), drone);
}

std::string scenario_file_yaml(const world::Scenario& scenario, const PipelineConfig& pipeline) {
  std::string text = world::scenario_to_yaml(scenario);
  text += "pipeline:\n";
  std::istringstream lines(pipeline_config_to_yaml(pipeline));
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) text += "  " + line + "\n";
  }
  return text;
}

void DroneSetupOptions::add_to(CLI::App& app) {
  app.add_option("--scenario", path_,
                 "plain scenario YAML with an optional pipeline: section (deploy/scenarios/...); trial K of an "
                 "experiment: orcamesh_experiments EXPERIMENT --write-trial K --out FILE")
      ->required();
}

}  // namespace orcamesh::drone
