#include "orcamesh/trial/drone_setup.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "orcamesh/config/config.hpp"
#include "orcamesh/trial/experiment.hpp"

namespace orcamesh::trial {
namespace {

const std::string kScenarios = ORCAMESH_SCENARIO_DIR;

TEST(DroneSetup, ScenarioFileGivesTheRunnersParametersForThatDrone) {
  const DroneSetup s = load_drone_setup(kScenarios + "/head_on.yaml", "drone2");
  EXPECT_FALSE(s.from_experiment);
  EXPECT_EQ(s.drone_index, 1u);
  EXPECT_EQ(s.params.drone, "drone2");
  const PipelineParams expected = make_pipeline_params(s.scenario, 1, PipelineConfig{});
  EXPECT_EQ(s.params.avoidance.max_speed_mps, expected.avoidance.max_speed_mps);
  EXPECT_EQ(s.params.avoidance.shape.radius_xy_m, expected.avoidance.shape.radius_xy_m);
}

TEST(DroneSetup, ExperimentFileUsesTheTrialsScenarioAndThePipelineSection) {
  const std::string path = kScenarios + "/experiments/table1_head_on.yaml";
  const ExperimentSpec spec = load_experiment_file(path);
  const DroneSetup s = load_drone_setup(path, "drone1", 3);
  EXPECT_TRUE(s.from_experiment);
  EXPECT_EQ(s.scenario.seed, trial_scenario(spec, 3).seed);
  EXPECT_EQ(s.pipeline.time_horizon_s, spec.pipeline.time_horizon_s);
  EXPECT_EQ(s.params.avoidance.time_horizon_s, spec.pipeline.time_horizon_s);
}

TEST(DroneSetup, UnknownDroneAndBadTrialAreRefused) {
  EXPECT_THROW((void)load_drone_setup(kScenarios + "/head_on.yaml", "drone9"), std::invalid_argument);
  EXPECT_THROW((void)load_drone_setup(kScenarios + "/head_on.yaml", "drone1", 1), std::invalid_argument);
  EXPECT_THROW((void)load_drone_setup(kScenarios + "/experiments/table1_head_on.yaml", "drone1", 100000),
               std::invalid_argument);
  EXPECT_THROW((void)load_drone_setup("/nonexistent.yaml", "drone1"), config::ConfigError);
}

}  // namespace
}  // namespace orcamesh::trial
