// An experiment file (deploy/scenarios/experiments/*.yaml) as orcamesh_experiments reads it:
// trial::experiment_from_yaml with the scenario path taken relative to the committed
// experiments folder (its scenarios are the seeds' `scenario:`), then trial 0 as the plain
// scenario file the mesh flies it from (trial_scenario_yaml), which the drone services read.
#include "orcamesh/drone/drone_setup.hpp"
#include "orcamesh/trial/experiment.hpp"
#include "yaml_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace orcamesh;
  const std::string text = fuzz::text_of(data, size);
  fuzz::expect_only_documented_errors([&] {
    const config::Node root = config::Node::parse(text, "fuzz.yaml");
    const trial::ExperimentSpec spec = trial::experiment_from_yaml(root, ORCAMESH_EXPERIMENTS_DIR);
    const std::string trial0 = trial::trial_scenario_yaml(spec, 0);
    const auto& drones = spec.scenario.drones;
    if (!drones.empty()) (void)drone::drone_setup_from_yaml(config::Node::parse(trial0, "trial0.yaml"), drones[0].name);
  });
  return 0;
}
