#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "orcamesh/config/config.hpp"
#include "orcamesh/drone/pipeline_config.hpp"
#include "orcamesh/trial/batch.hpp"
#include "orcamesh/trial/report.hpp"
#include "orcamesh/world/scenario.hpp"

namespace orcamesh::trial {
namespace {

const std::string kExperiments = std::string(ORCAMESH_SCENARIO_DIR) + "/experiments";

// A short head-on encounter (3 m each side, 0.7 m/s): the pass is about 4 s in.
world::Scenario short_head_on(std::uint64_t seed) {
  world::Scenario s = world::head_on_scenario(seed);
  s.drones[0].start_position_m.x() = -3.0;
  s.drones[1].start_position_m.x() = 3.0;
  s.drones[1].start_position_m.y() = 0.05;
  s.duration_s = 9.0;
  return s;
}

TrialOptions fast_options() {
  TrialOptions o;
  o.pipeline.detector_decimate = 2.0;  // the Table I batch's setting
  o.stop_after_pass_s = 1.0;
  return o;
}

TEST(Experiment, ShippedExperimentFilesLoadWithThePapersSetUp) {
  const ExperimentSpec t1 = load_experiment_file(kExperiments + "/table1_head_on.yaml");
  EXPECT_EQ(t1.trials, 108u);
  EXPECT_EQ(t1.kind, ExperimentKind::HeadOn);
  ASSERT_EQ(t1.scenario.drones.size(), 2u);
  EXPECT_NEAR(t1.scenario.drones[0].start_position_m.z(), 2.0, 1e-12);  // about 2 m up
  EXPECT_NEAR(std::abs(t1.scenario.drones[0].pilot.direction.x()), 1.0, 1e-12);  // along x
  const ExperimentSpec nc = load_experiment_file(kExperiments + "/noncooperative.yaml");
  EXPECT_EQ(nc.kind, ExperimentKind::NonCooperative);
  EXPECT_FALSE(nc.scenario.drones[1].cooperative);
  EXPECT_EQ(nc.scenario.drones[1].pilot.type, world::PilotSpec::Type::stationary);
  EXPECT_EQ(load_experiment_file(kExperiments + "/error_vs_distance.yaml").kind, ExperimentKind::ErrorVsDistance);
  EXPECT_NO_THROW(load_experiment_file(kExperiments + "/ci_head_on_small.yaml"));
}

TEST(Experiment, ShippedKeepRightFilesAreTheirPlainTwinsWithOnlyThePassingRuleChanged) {
  EXPECT_EQ(load_experiment_file(kExperiments + "/table1_head_on.yaml").pipeline.passing_rule,
            avoidance::PassingRule::kPlain)
      << "Table I stays the paper's plain ORCA";
  for (const char* twin : {"table1_head_on", "fast_head_on", "crossing_90", "converge_3", "crossing_30", "crossing_60",
                           "crossing_120", "crossing_150", "swap_4", "swap_6", "swap_8", "overtaking",
                           "altitude_offset"}) {
    SCOPED_TRACE(twin);
    const ExperimentSpec plain = load_experiment_file(kExperiments + "/" + twin + ".yaml");
    const ExperimentSpec kr = load_experiment_file(kExperiments + "/" + twin + "_keep_right.yaml");
    EXPECT_EQ(plain.pipeline.passing_rule, avoidance::PassingRule::kPlain);
    EXPECT_EQ(kr.pipeline.passing_rule, avoidance::PassingRule::kKeepRight);
    drone::PipelineConfig same = kr.pipeline;
    same.passing_rule = plain.pipeline.passing_rule;
    EXPECT_EQ(drone::pipeline_config_to_yaml(same), drone::pipeline_config_to_yaml(plain.pipeline));
    EXPECT_EQ(world::scenario_to_yaml(kr.scenario), world::scenario_to_yaml(plain.scenario));
    EXPECT_EQ(kr.trials, plain.trials);
    EXPECT_EQ(kr.first_seed, plain.first_seed);
    EXPECT_EQ(kr.start_offset_sigma_m, plain.start_offset_sigma_m);
    EXPECT_EQ(kr.speed_sigma_mps, plain.speed_sigma_mps);
    EXPECT_EQ(kr.stop_after_pass_s, plain.stop_after_pass_s);
  }
}

TEST(Experiment, UnknownKeyOrBadKindFailsNamingTheKey) {
  const std::string base = "experiment:\n  name: x\n  scenario: head_on.scenario.yaml\n  trials: 2\n";
  try {
    experiment_from_yaml(config::Node::parse(base + "  trails: 3\n"), kExperiments);
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("experiment.trails"), std::string::npos);
  }
  EXPECT_THROW(experiment_from_yaml(config::Node::parse(base + "  kind: dance\n"), kExperiments), config::ConfigError);
  EXPECT_THROW(experiment_from_yaml(config::Node::parse(base + "scoring:\n  outcome: {test: sideways}\n"), kExperiments),
               config::ConfigError);
}

TEST(Experiment, TrialScenarioIsSeededByItsOwnSeedOnly) {
  const ExperimentSpec spec = load_experiment_file(kExperiments + "/table1_head_on.yaml");
  const world::Scenario a = trial_scenario(spec, 5), b = trial_scenario(spec, 5), c = trial_scenario(spec, 6);
  EXPECT_EQ(a.seed, spec.first_seed + 5);
  EXPECT_EQ(a.drones[0].start_position_m, b.drones[0].start_position_m);
  EXPECT_NE(a.drones[0].start_position_m, c.drones[0].start_position_m);
  EXPECT_NE(a.drones[0].start_position_m, spec.scenario.drones[0].start_position_m);
  EXPECT_THROW(trial_scenario(spec, spec.trials), std::out_of_range);
}

TEST(Runner, HeadOnPairPassesWithoutCollisionAndBothTrackEachOther) {
  const TrialResult r = run_trial(short_head_on(7), fast_options());
  ASSERT_TRUE(r.error.empty());
  ASSERT_EQ(r.pairs.size(), 1u);
  const scoring::PairOutcome& p = r.pairs[0];
  EXPECT_FALSE(p.separation.collision);
  EXPECT_TRUE(r.world_collisions.empty());
  EXPECT_TRUE(p.a_tracked_b);
  EXPECT_TRUE(p.b_tracked_a);
  EXPECT_TRUE(p.avoided);  // on a collision course, both corrected
  EXPECT_TRUE(p.outcome == scoring::Outcome::Smooth || p.outcome == scoring::Outcome::ReciprocalDance);
  // They did pass: drone1 ends beyond drone2's start side of the meeting point.
  const auto& d1 = r.record.drone("drone1").truth.samples().back();
  const auto& d2 = r.record.drone("drone2").truth.samples().back();
  EXPECT_GT(d1.p_world_m.x(), d2.p_world_m.x());
  // The pilots hold their altitude (about 2 m): nobody sinks to the floor.
  for (const auto& d : r.record.drones) {
    for (const auto& s : d.truth.samples()) ASSERT_NEAR(s.p_world_m.z(), 2.0, 0.3) << d.name << " at " << s.stamp_s;
  }
  // Motion capture at 100 Hz, frames at 30 Hz per drone.
  const double t = r.stats.simulated_s;
  EXPECT_NEAR(static_cast<double>(r.record.drone("drone1").truth.samples().size()), 100.0 * t, 2.0);
  EXPECT_NEAR(static_cast<double>(r.stats.frames), 2 * 30.0 * t, 3.0);
}

TEST(Runner, NonCooperativeDroneNeverTracksAndTheOtherAvoidsAlone) {
  world::Scenario s = short_head_on(3);
  s.drones[1].cooperative = false;
  s.drones[1].pilot.type = world::PilotSpec::Type::stationary;
  s.drones[1].start_position_m.x() = 1.0;
  const TrialResult r = run_trial(s, fast_options());
  ASSERT_EQ(r.pairs.size(), 1u);
  EXPECT_EQ(r.pairs[0].outcome, scoring::Outcome::OneNonCooperative);
  EXPECT_TRUE(r.record.drone("drone2").estimates.empty());
  EXPECT_TRUE(r.pairs[0].a_tracked_b);
  EXPECT_FALSE(r.pairs[0].separation.collision);
  EXPECT_TRUE(r.pairs[0].a_tracked_b);
  // The cooperative drone had to avoid the hovering one (it was in its velocity obstacle).
  bool in_vo = false;
  for (const auto& c : r.record.drone("drone1").corrections) in_vo = in_vo || c.in_velocity_obstacle;
  EXPECT_TRUE(in_vo);
  EXPECT_LT(r.pairs[0].separation.min_center_distance_m, 1.5);
}

TEST(Batch, SameSeedsGiveTheSameTableWhateverTheThreadCount) {
  ExperimentSpec spec = load_experiment_file(kExperiments + "/ci_head_on_small.yaml");
  spec.pipeline.detector_decimate = 2.0;
  spec.scenario.drones[0].start_position_m.x() = -3.0;
  spec.scenario.drones[1].start_position_m.x() = 3.0;
  spec.stop_after_pass_s = 1.0;
  BatchOptions one;
  one.threads = 1;
  one.limit = 2;
  BatchOptions two = one;
  two.threads = 2;
  const BatchResult a = run_batch(spec, one);
  const BatchResult b = run_batch(spec, two);
  ASSERT_EQ(a.pairs.size(), 2u);
  ASSERT_EQ(b.pairs.size(), 2u);
  EXPECT_EQ(a.failed, 0u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(a.pairs[k].outcome, b.pairs[k].outcome);
    EXPECT_EQ(a.pairs[k].separation.min_center_distance_m, b.pairs[k].separation.min_center_distance_m);
    EXPECT_EQ(a.pairs[k].a_measured, b.pairs[k].a_measured);
    EXPECT_EQ(a.trials[k].record.drones[0].estimates.size(), b.trials[k].record.drones[0].estimates.size());
  }
  // Outcome counts sum to the pairs; no collision in this encounter.
  std::size_t sum = 0;
  for (std::size_t c : a.table.count) sum += c;
  EXPECT_EQ(sum, a.table.total);
  EXPECT_EQ(a.table.total_collisions(), 0u);
  EXPECT_EQ(table1_markdown(a), table1_markdown(b));

  // The report files are written.
  const std::string dir = (std::filesystem::temp_directory_path() / "orcamesh_trial_test_report").string();
  const auto files = write_report(a, dir);
  EXPECT_GE(files.size(), 3u);
  for (const std::string& f : files) EXPECT_TRUE(std::filesystem::exists(f)) << f;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace orcamesh::trial
