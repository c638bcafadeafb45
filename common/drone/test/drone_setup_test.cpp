// The on-board setup read from a plain scenario file: the runner's parameters for that drone,
// the pipeline section read strictly, experiment files refused with the way out, and the
// written file giving back the same setup.
#include "orcamesh/drone/drone_setup.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "expect_same_params.hpp"
#include "orcamesh/config/config.hpp"

namespace orcamesh::drone {
namespace {

const std::string kScenarios = ORCAMESH_SCENARIO_DIR;

void expect_config_error(const std::string& text, const std::string& key, const std::string& reason) {
  try {
    (void)drone_setup_from_yaml(config::Node::parse(text, "bad.yaml"), "drone1");
    ADD_FAILURE() << "no error for key " << key;
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
  }
}

TEST(DroneSetup, ScenarioFileWithoutPipelineGivesTheRunnersDefaultParametersForThatDrone) {
  const DroneSetup s = load_drone_setup(kScenarios + "/head_on.yaml", "drone2");
  EXPECT_EQ(s.source, kScenarios + "/head_on.yaml");
  EXPECT_EQ(s.drone_index, 1u);
  EXPECT_EQ(s.params.drone, "drone2");
  testing::expect_same_params(s.params, make_pipeline_params(world::load_scenario_file(kScenarios + "/head_on.yaml"),
                                                             1, PipelineConfig{}));
}

TEST(DroneSetup, PipelineSectionOfAPlainScenarioSetsTheCoresParameters) {
  const std::string text =
      "drones:\n  - {name: a}\n  - {name: b}\n"
      "pipeline:\n  time_horizon_s: 2.5\n  detector_decimate: 2\n  orca_radius_m: 0.6\n";
  const DroneSetup s = drone_setup_from_yaml(config::Node::parse(text), "b");
  EXPECT_EQ(s.pipeline.time_horizon_s, 2.5);
  EXPECT_EQ(s.params.avoidance.time_horizon_s, 2.5);
  EXPECT_EQ(s.params.detector.decimate, 2.0);
  EXPECT_EQ(s.params.avoidance.shape.radius_xy_m, 0.6);
  EXPECT_EQ(s.params.estimator.own_drone, "b");
  // The world reads the same file and passes over the section.
  EXPECT_EQ(world::parse_scenario(text).drones.size(), 2u);
}

TEST(DroneSetup, UnknownKeysInThePipelineOrTheScenarioAreNamed) {
  expect_config_error("drones:\n  - {}\npipeline:\n  time_horizon: 2\n", "pipeline.time_horizon", "unknown key");
  expect_config_error("drones:\n  - {}\npipeline:\n  states_on: sideways\n", "pipeline.states_on", "must be inputs or frames");
  expect_config_error("drones:\n  - {}\ncamra: {}\n", "camra", "unknown key");
}

TEST(DroneSetup, ExperimentFileIsRefusedNamingTheCommandThatWritesATrialsScenario) {
  try {
    (void)load_drone_setup(kScenarios + "/experiments/table1_head_on.yaml", "drone1");
    ADD_FAILURE() << "an experiment file was read as a scenario";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), "experiment");
    EXPECT_NE(std::string(e.what()).find("--write-trial K"), std::string::npos) << e.what();
  }
}

TEST(DroneSetup, UnknownDroneAndMissingFileAreRefused) {
  EXPECT_THROW((void)load_drone_setup(kScenarios + "/head_on.yaml", "drone9"), std::invalid_argument);
  EXPECT_THROW((void)load_drone_setup("/nonexistent.yaml", "drone1"), config::ConfigError);
}

TEST(DroneSetup, WrittenScenarioFileGivesBackTheSameScenarioPipelineAndParameters) {
  world::Scenario sc = world::load_scenario_file(kScenarios + "/crossing_4.yaml");
  sc.seed = 42;
  sc.drones[2].start_position_m.x() += 0.0123456789;
  PipelineConfig pc;
  pc.detector_decimate = 2.0;
  pc.time_horizon_s = 2.2;
  pc.other_accel_psd = 1.0 / 3.0;
  const std::string text = scenario_file_yaml(sc, pc);
  for (std::size_t i = 0; i < sc.drones.size(); ++i) {
    SCOPED_TRACE(sc.drones[i].name);
    const DroneSetup s = drone_setup_from_yaml(config::Node::parse(text, "written"), sc.drones[i].name);
    EXPECT_EQ(s.drone_index, i);
    EXPECT_EQ(world::scenario_to_yaml(s.scenario), world::scenario_to_yaml(sc));  // every field (world test)
    EXPECT_EQ(pipeline_config_to_yaml(s.pipeline), pipeline_config_to_yaml(pc));
    testing::expect_same_params(s.params, make_pipeline_params(sc, i, pc));
  }
}

}  // namespace
}  // namespace orcamesh::drone
