// An experiment's trial k as the plain scenario file the mesh flies it from: the file written
// for trial k (orcamesh_experiments --write-trial K) gives every process exactly what the
// in-process runner flies as trial k: the world's scenario (sim, pilots, logger) and each
// drone's core parameters (drone services, drone::load_drone_setup).
#include <filesystem>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "expect_same_params.hpp"
#include "orcamesh/drone/drone_setup.hpp"
#include "orcamesh/trial/experiment.hpp"

namespace orcamesh::trial {
namespace {

namespace fs = std::filesystem;
const std::string kExperiments = std::string(ORCAMESH_SCENARIO_DIR) + "/experiments";

TEST(TrialScenarioFile, WrittenTrialGivesTheRunnersScenarioAndEveryDronesParametersExactly) {
  const fs::path dir = fs::temp_directory_path() / ("orcamesh_trial_file_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* name : {"table1_head_on.yaml", "noncooperative.yaml", "error_vs_distance.yaml",
                           "ci_head_on_small.yaml", "table1_head_on_keep_right.yaml"}) {
    const ExperimentSpec spec = load_experiment_file(kExperiments + "/" + name);
    for (const std::size_t k : {std::size_t{0}, std::size_t{1}, spec.trials - 1}) {
      if (k >= spec.trials) continue;
      SCOPED_TRACE(std::string(name) + " trial " + std::to_string(k));
      const fs::path file = dir / ("trial_" + std::to_string(k) + ".yaml");
      write_trial_scenario(spec, k, file.string());
      const world::Scenario expected = trial_scenario(spec, k);
      // What the world's processes read.
      const world::Scenario world_reads = world::load_scenario_file(file.string());
      EXPECT_EQ(world_reads.seed, spec.first_seed + k);
      EXPECT_EQ(world::scenario_to_yaml(world_reads), world::scenario_to_yaml(expected));
      EXPECT_EQ(world_reads.drones[0].start_position_m, expected.drones[0].start_position_m);
      EXPECT_EQ(world_reads.drones[0].pilot.speed_mps, expected.drones[0].pilot.speed_mps);
      // What each drone's services read.
      for (std::size_t i = 0; i < expected.drones.size(); ++i) {
        const drone::DroneSetup s = drone::load_drone_setup(file.string(), expected.drones[i].name);
        EXPECT_EQ(drone::pipeline_config_to_yaml(s.pipeline), drone::pipeline_config_to_yaml(spec.pipeline));
        drone::testing::expect_same_params(s.params, make_pipeline_params(expected, i, spec.pipeline));
      }
    }
  }
  EXPECT_THROW(write_trial_scenario(load_experiment_file(kExperiments + "/ci_head_on_small.yaml"), 100000,
                                    (dir / "x.yaml").string()),
               std::out_of_range);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace orcamesh::trial
