// The scenario suite's grid (geometry x sensing x avoidance): sensing options and passing rules
// applied to an experiment, the labels the suite's table reads, and random traffic in a box.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "orcamesh/config/config.hpp"
#include "orcamesh/drone/pipeline_params.hpp"
#include "orcamesh/trial/experiment.hpp"
#include "orcamesh/trial/shard.hpp"
#include "orcamesh/world/rig.hpp"
#include "orcamesh/world/scenario.hpp"

namespace orcamesh::trial {
namespace {

const std::string kScenarios = ORCAMESH_SCENARIO_DIR;
const std::string kExperiments = kScenarios + "/experiments";
const std::string kSensing = kScenarios + "/sensing";

SensingOption sensing(const std::string& file, const ExperimentSpec& spec) {
  return load_sensing_file(kSensing + "/" + file, spec.scenario.camera);
}

// A variant of the level option: its name, the level option's three cameras and the gaze.
SensingOption level_variant(const std::string& name, const ExperimentSpec& spec, const SensingOption& level) {
  const SensingOption o = sensing(name + ".yaml", spec);
  EXPECT_EQ(o.name, name);
  EXPECT_EQ(o.rig.size(), level.rig.size());
  for (std::size_t k = 0; k < std::min(o.rig.size(), level.rig.size()); ++k) {
    EXPECT_EQ(o.rig[k].yaw_deg, level.rig[k].yaw_deg) << name;
  }
  EXPECT_TRUE(o.active_yaw) << name;
  return o;
}

TEST(SuiteGrid, ShippedSensingOptionsLoadWithTheirRigsAndGaze) {
  const ExperimentSpec spec = load_experiment_file(kExperiments + "/table1_head_on.yaml");
  EXPECT_TRUE(sensing("paper.yaml", spec).rig.empty());
  EXPECT_FALSE(sensing("paper.yaml", spec).active_yaw);
  EXPECT_TRUE(sensing("active_yaw.yaml", spec).rig.empty());
  EXPECT_TRUE(sensing("active_yaw.yaml", spec).active_yaw);
  const SensingOption sides = sensing("front_sides.yaml", spec);
  ASSERT_EQ(sides.rig.size(), 3u);
  EXPECT_EQ(sides.rig[1].yaw_deg, 90.0);
  EXPECT_EQ(sides.rig[2].yaw_deg, -90.0);
  EXPECT_FALSE(sides.active_yaw);
  // Only the level option sets avoid_in_plane: elsewhere the pipeline's own (the paper's 3-D
  // ORCA) stays.
  EXPECT_FALSE(sides.avoid_in_plane.has_value());
  EXPECT_FALSE(sensing("paper.yaml", spec).avoid_in_plane.has_value());
  EXPECT_FALSE(spec.pipeline.avoid_in_plane) << "Table I flies the paper's 3-D ORCA";
  const SensingOption ring = sensing("ring4.yaml", spec);
  ASSERT_EQ(ring.rig.size(), 4u);
  // The ring sees all around: every bearing is within some camera's half field of view.
  for (int bearing = -180; bearing < 180; ++bearing) {
    const bool seen = std::any_of(ring.rig.begin(), ring.rig.end(), [&](const world::RigCamera& c) {
      const double off = std::remainder(bearing - c.yaw_deg, 360.0);
      return std::abs(off) <= 0.5 * c.hfov_deg;
    });
    EXPECT_TRUE(seen) << "bearing " << bearing << " deg";
  }
  const SensingOption both = sensing("front_sides_active_yaw.yaml", spec);
  EXPECT_EQ(both.rig.size(), 3u);
  EXPECT_TRUE(both.active_yaw);
  EXPECT_FALSE(both.avoid_in_plane.has_value());
  const SensingOption level = sensing("front_sides_active_yaw_level.yaml", spec);
  EXPECT_EQ(level.name, "front_sides_active_yaw_level");
  ASSERT_EQ(level.rig.size(), 3u);
  for (std::size_t k = 0; k < level.rig.size(); ++k) {
    EXPECT_EQ(level.rig[k].yaw_deg, both.rig[k].yaw_deg) << "the same cameras as front_sides_active_yaw";
  }
  EXPECT_TRUE(level.active_yaw);
  ASSERT_TRUE(level.avoid_in_plane.has_value());
  EXPECT_TRUE(*level.avoid_in_plane);
  ExperimentSpec flown = spec;
  apply_sensing(flown, level);
  EXPECT_TRUE(flown.pipeline.avoid_in_plane) << "the option reaches every drone's avoidance";
  EXPECT_TRUE(flown.pipeline.active_yaw);
  EXPECT_EQ(flown.pipeline.coasting_margin_sigmas, 0.0) << "only the margin option grows coasting tracks";
  EXPECT_FALSE(level.coasting_margin_sigmas.has_value());
  const SensingOption margin = level_variant("front_sides_yaw_level_margin", spec, level);
  EXPECT_EQ(margin.avoid_in_plane, std::optional<bool>(true));
  ExperimentSpec grown = spec;
  apply_sensing(grown, margin);
  EXPECT_TRUE(grown.pipeline.avoid_in_plane);
  const avoidance::Params a = drone::make_pipeline_params(trial_scenario(grown, 0), 1, grown.pipeline).avoidance;
  EXPECT_EQ(a.coasting_margin_sigmas, 2.0) << "the option reaches every drone's avoidance";
  EXPECT_EQ(a.coasting_margin_max_m, 0.45);
  EXPECT_EQ(drone::make_pipeline_params(trial_scenario(spec, 0), 1, spec.pipeline).avoidance.coasting_margin_sigmas,
            0.0) << "Table I flies the paper's fixed ellipsoid";
  EXPECT_FALSE(grown.pipeline.avoid_in_plane_always);
  const SensingOption planar = level_variant("front_sides_active_yaw_planar", spec, level);
  EXPECT_FALSE(planar.coasting_margin_sigmas.has_value());
  ExperimentSpec flat = spec;
  apply_sensing(flat, planar);
  const avoidance::Params p = drone::make_pipeline_params(trial_scenario(flat, 0), 1, flat.pipeline).avoidance;
  EXPECT_TRUE(p.avoid_in_plane);
  EXPECT_TRUE(p.avoid_in_plane_always) << "the option reaches every drone's avoidance";
  EXPECT_FALSE(drone::make_pipeline_params(trial_scenario(spec, 0), 1, spec.pipeline).avoidance.avoid_in_plane_always);
  const SensingOption normals = level_variant("front_sides_yaw_level_normals", spec, level);
  EXPECT_EQ(normals.avoid_in_plane, std::optional<bool>(true));
  EXPECT_FALSE(level.tag_normal_placement.has_value());
  ExperimentSpec placed = spec;
  apply_sensing(placed, normals);
  const estimation::EstimatorParams e =
      drone::make_pipeline_params(trial_scenario(placed, 0), 1, placed.pipeline).estimator;
  EXPECT_TRUE(e.tag_normal_placement) << "the option reaches every drone's estimator";
  EXPECT_FALSE(drone::make_pipeline_params(trial_scenario(spec, 0), 1, spec.pipeline).estimator.tag_normal_placement)
      << "Table I flies the paper's line-of-sight model";
  const SensingOption images = level_variant("front_sides_yaw_level_images", spec, level);
  EXPECT_EQ(images.avoid_in_plane, std::optional<bool>(true));
  EXPECT_FALSE(images.tag_normal_placement.has_value());
  EXPECT_FALSE(level.active_yaw_image_blindness.has_value());
  ExperimentSpec told = spec;
  apply_sensing(told, images);
  EXPECT_TRUE(drone::make_pipeline_params(trial_scenario(told, 0), 1, told.pipeline).gaze.image_blindness)
      << "the option reaches every drone's gaze";
  ExperimentSpec level_flown = spec;
  apply_sensing(level_flown, level);
  EXPECT_FALSE(drone::make_pipeline_params(trial_scenario(level_flown, 0), 1, level_flown.pipeline).gaze.image_blindness)
      << "the level option's gaze is the one its results were flown with";
}

TEST(SuiteGrid, ApplyingASensingOptionChangesOnlyTheRigTheGazeAndTheName) {
  const ExperimentSpec plain = load_experiment_file(kExperiments + "/crossing_90.yaml");
  ExperimentSpec s = plain;
  apply_sensing(s, sensing("front_sides_active_yaw.yaml", s));
  EXPECT_EQ(s.name, "crossing_90-front_sides_active_yaw");
  EXPECT_EQ(s.geometry, "crossing_90");
  EXPECT_EQ(sensing_label(s), "front_sides_active_yaw");
  EXPECT_EQ(world::rig_of(s.scenario).size(), 3u);
  EXPECT_TRUE(s.pipeline.active_yaw);
  world::Scenario back = s.scenario;
  back.rig = plain.scenario.rig;
  EXPECT_EQ(world::scenario_to_yaml(back), world::scenario_to_yaml(plain.scenario));
  drone::PipelineConfig p = s.pipeline;
  p.active_yaw = plain.pipeline.active_yaw;
  EXPECT_EQ(drone::pipeline_config_to_yaml(p), drone::pipeline_config_to_yaml(plain.pipeline));
  // Each trial is the plain file's trial with the rig: the same seeds, starts and pilots.
  const world::Scenario a = trial_scenario(plain, 7), b = trial_scenario(s, 7);
  EXPECT_EQ(a.seed, b.seed);
  ASSERT_EQ(a.drones.size(), b.drones.size());
  for (std::size_t i = 0; i < a.drones.size(); ++i) {
    EXPECT_EQ(a.drones[i].start_position_m, b.drones[i].start_position_m);
    EXPECT_EQ(a.drones[i].pilot.speed_mps, b.drones[i].pilot.speed_mps);
  }
  // The paper's option undoes a rig and a gaze the file had.
  ExperimentSpec rigged = load_experiment_file(kExperiments + "/crossing_90_rig.yaml");
  ASSERT_EQ(rigged.scenario.rig.size(), 3u);
  EXPECT_EQ(sensing_label(rigged), "front_sides") << "the shipped rig twin names its sensing file";
  EXPECT_EQ(rigged.name, "crossing_90_rig");
  // A rig from the scenario itself, no sensing file: labelled by its cameras.
  ExperimentSpec own = plain;
  own.scenario.rig = rigged.scenario.rig;
  EXPECT_EQ(sensing_label(own), "front+left+right");
  own.pipeline.active_yaw = true;
  EXPECT_EQ(sensing_label(own), "front+left+right+active_yaw");
  apply_sensing(rigged, sensing("paper.yaml", rigged));
  EXPECT_TRUE(rigged.scenario.rig.empty());
  EXPECT_EQ(sensing_label(rigged), "paper");
}

TEST(SuiteGrid, PassingRuleOverrideAndLabels) {
  ExperimentSpec s = load_experiment_file(kExperiments + "/crossing_90.yaml");
  EXPECT_EQ(avoidance_label(s), "plain");
  EXPECT_EQ(sensing_label(s), "paper");
  apply_passing_rule(s, avoidance::PassingRule::kKeepRight);
  EXPECT_EQ(s.name, "crossing_90-keep_right");
  EXPECT_EQ(s.pipeline.passing_rule, avoidance::PassingRule::kKeepRight);
  EXPECT_EQ(avoidance_label(s), "keep right");
  const ExperimentSpec twin = load_experiment_file(kExperiments + "/crossing_90_keep_right.yaml");
  EXPECT_EQ(twin.geometry, "crossing_90") << "a twin's row sits with its plain geometry";
  EXPECT_EQ(avoidance_label(twin), "keep right");
  EXPECT_EQ(sensing_label(load_experiment_file(kExperiments + "/crossing_90_active_yaw.yaml")), "active_yaw");
}

TEST(SuiteGrid, TheFingerprintTellsSensingAndPassingRuleApart) {
  const std::string file = kExperiments + "/ci_head_on_small.yaml";
  const ExperimentSpec base = load_experiment_file(file);
  ExperimentSpec yaw = base, kr = base;
  apply_sensing(yaw, sensing("active_yaw.yaml", yaw));
  apply_passing_rule(kr, avoidance::PassingRule::kKeepRight);
  const std::string f0 = experiment_fingerprint(file, base);
  EXPECT_EQ(f0, experiment_fingerprint(file, load_experiment_file(file)));
  EXPECT_NE(f0, experiment_fingerprint(file, yaw));
  EXPECT_NE(f0, experiment_fingerprint(file, kr));
  EXPECT_NE(experiment_fingerprint(file, yaw), experiment_fingerprint(file, kr));
}

TEST(SuiteGrid, ASensingFileInTheExperimentFileIsFlownUnderTheFilesOwnName) {
  const std::string text = "experiment:\n  name: x\n  scenario: head_on.scenario.yaml\n  trials: 2\n"
                           "sensing: ../sensing/ring4.yaml\n";
  const ExperimentSpec s = experiment_from_yaml(config::Node::parse(text), kExperiments);
  EXPECT_EQ(s.name, "x");
  EXPECT_EQ(s.scenario.rig.size(), 4u);
  EXPECT_EQ(sensing_label(s), "ring4");
  EXPECT_FALSE(s.sensing_path.empty());
}

TEST(SuiteGrid, ASensingFileWithAvoidInPlaneSetsThePipelinesAndOneWithoutLeavesIt) {
  const ExperimentSpec spec = load_experiment_file(kExperiments + "/ci_head_on_small.yaml");
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "orcamesh_suite_grid_in_plane";
  std::filesystem::create_directories(dir);
  const std::string on = (dir / "on.yaml").string(), off = (dir / "off.yaml").string();
  std::ofstream(on) << "name: x\navoid_in_plane: true\n";
  std::ofstream(off) << "name: y\n";
  ExperimentSpec a = spec;
  apply_sensing(a, load_sensing_file(on, spec.scenario.camera));
  EXPECT_TRUE(a.pipeline.avoid_in_plane);
  EXPECT_TRUE(drone::make_pipeline_params(trial_scenario(a, 0), 0, a.pipeline).avoidance.avoid_in_plane);
  ExperimentSpec b = a;
  apply_sensing(b, load_sensing_file(off, spec.scenario.camera));
  EXPECT_TRUE(b.pipeline.avoid_in_plane) << "absent: the pipeline's own setting stays";
  std::filesystem::remove_all(dir);
}

TEST(SuiteGrid, BadSensingFilesFailNamingTheKey) {
  const ExperimentSpec spec = load_experiment_file(kExperiments + "/ci_head_on_small.yaml");
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "orcamesh_suite_grid_test";
  std::filesystem::create_directories(dir);
  auto expect_key = [&](const std::string& body, const std::string& key) {
    const std::string path = (dir / "s.yaml").string();
    std::ofstream(path) << body;
    try {
      load_sensing_file(path, spec.scenario.camera);
      ADD_FAILURE() << "accepted: " << body;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_key("name: Sides\n", "name");
  expect_key("name: keep_right\n", "name");  // would share the folder of --passing-rule keep_right
  expect_key("name: x\nactive_yaw: maybe\n", "active_yaw");
  expect_key("name: x\navoid_in_plane: 3\n", "avoid_in_plane");
  expect_key("name: x\ncoasting_margin_sigmas: -1\n", "coasting_margin_sigmas");
  expect_key("name: x\ncoasting_margin_sigmas: wide\n", "coasting_margin_sigmas");
  expect_key("name: x\ncoasting_margin_max_m: 20\n", "coasting_margin_max_m");
  expect_key("name: x\navoid_in_plane_always: often\n", "avoid_in_plane_always");
  expect_key("name: x\ntag_normal_placement: sometimes\n", "tag_normal_placement");
  expect_key("name: x\nrig: [{name: a}, {name: a}]\n", "rig");
  expect_key("name: x\nrigs: []\n", "rigs");
  std::filesystem::remove_all(dir);
  EXPECT_THROW(experiment_from_yaml(config::Node::parse("experiment:\n  name: x\n  scenario: head_on.scenario.yaml\n"
                                                        "  trials: 2\nsensing: nowhere.yaml\n"),
                                    kExperiments),
               config::ConfigError);
}

TEST(Traffic, EveryTrialPlacesTheDronesApartInTheBoxOnStraightCoursesAcrossIt) {
  const ExperimentSpec spec = load_experiment_file(kExperiments + "/traffic_6.yaml");
  ASSERT_TRUE(spec.traffic.enabled);
  const TrafficSpec& t = spec.traffic;
  ASSERT_EQ(spec.scenario.drones.size(), 6u);
  double heading_spread = 0.0;
  for (std::size_t k = 0; k < 60; ++k) {
    SCOPED_TRACE(k);
    const world::Scenario s = trial_scenario(spec, k);
    ASSERT_EQ(s.drones.size(), 6u);
    for (std::size_t i = 0; i < s.drones.size(); ++i) {
      const world::DroneSpec& d = s.drones[i];
      EXPECT_EQ(d.name, spec.scenario.drones[i].name);
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(d.start_position_m[a], t.box_min_m[a]);
        EXPECT_LE(d.start_position_m[a], t.box_max_m[a]);
      }
      for (std::size_t j = 0; j < i; ++j) {
        EXPECT_GE((d.start_position_m - s.drones[j].start_position_m).norm(), t.min_start_separation_m);
      }
      EXPECT_EQ(d.pilot.type, world::PilotSpec::Type::straight);
      EXPECT_NEAR(d.pilot.direction.norm(), 1.0, 1e-12);
      EXPECT_EQ(d.pilot.direction.z(), 0.0);
      EXPECT_LT(d.pilot.altitude_m, 0.0);  // holds its start altitude
      EXPECT_NEAR(d.start_yaw_rad, std::atan2(d.pilot.direction.y(), d.pilot.direction.x()), 1e-12);
      EXPECT_GE(d.pilot.speed_mps, t.speed_min_mps);
      EXPECT_LE(d.pilot.speed_mps, t.speed_max_mps);
      // The goal is in the box and min_path_m away, and the box is convex: the first min_path_m
      // of the course stay inside it.
      const world::Vec3 along = d.start_position_m + t.min_path_m * d.pilot.direction;
      EXPECT_GE(along.x(), t.box_min_m.x() - 1e-9);
      EXPECT_LE(along.x(), t.box_max_m.x() + 1e-9);
      EXPECT_GE(along.y(), t.box_min_m.y() - 1e-9);
      EXPECT_LE(along.y(), t.box_max_m.y() + 1e-9);
      heading_spread += std::abs(d.start_yaw_rad);
    }
  }
  EXPECT_GT(heading_spread / 360.0, 1.0) << "headings spread over the circle (mean |yaw| ~ pi/2)";
}

TEST(Traffic, TheDrawIsTheTrialSeedsAlone) {
  const ExperimentSpec spec = load_experiment_file(kExperiments + "/traffic_6.yaml");
  const world::Scenario a = trial_scenario(spec, 3), b = trial_scenario(spec, 3), c = trial_scenario(spec, 4);
  EXPECT_EQ(world::scenario_to_yaml(a), world::scenario_to_yaml(b));
  EXPECT_NE(a.drones[0].start_position_m, c.drones[0].start_position_m);
  ExperimentSpec later = spec;
  later.first_seed += 3;
  EXPECT_EQ(world::scenario_to_yaml(trial_scenario(later, 0)), world::scenario_to_yaml(a));
}

TEST(Traffic, BadTrafficSectionsFailNamingTheKey) {
  const std::string base = "experiment:\n  name: x\n  scenario: traffic_6.scenario.yaml\n  trials: 2\n";
  auto expect_key = [&](const std::string& traffic, const std::string& key) {
    try {
      experiment_from_yaml(config::Node::parse(base + "traffic:\n" + traffic), kExperiments);
      ADD_FAILURE() << "accepted: " << traffic;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_key("  box_min: [0, 0, 1]\n", "traffic.box_min");
  expect_key("  speed_mps: [1.0]\n", "traffic.speed_mps");
  expect_key("  speed_mps: [1.0, 0.5]\n", "traffic.speed_mps");
  expect_key("  box_min_m: [0, 0, 1.6]\n  box_max_m: [1, 1, 2]\n  min_path_m: 0.5\n", "min_start_separation_m");
  expect_key("  min_path_m: 20\n", "traffic.min_path_m");
  expect_key("  box_min_m: [-4, -4, 0.1]\n", "traffic.box_min_m");
  expect_key("  box_max_m: [4, -5, 2]\n", "traffic.box_max_m");
  expect_key("  min_path_m: 5.7\n", "traffic.min_path_m");  // half the 8 x 8 box's diagonal is 5.66
  try {
    experiment_from_yaml(config::Node::parse(base + "  speed_sigma_mps: 0.05\ntraffic: {}\n"), kExperiments);
    ADD_FAILURE() << "traffic with speed_sigma_mps accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("speed_sigma_mps"), std::string::npos) << e.what();
  }
}

TEST(Traffic, TheLongestAllowedPathIsDrawnForEveryTrial) {
  // min_path_m at its bound, half the box's diagonal: a start near the centre has no goal that
  // far, so the draw must move the start rather than fail.
  const std::string text = "experiment:\n  name: x\n  scenario: traffic_6.scenario.yaml\n  trials: 108\n"
                           "traffic: {box_min_m: [-4, -4, 1.6], box_max_m: [4, 4, 2.4], min_path_m: 5.65,\n"
                           "          min_start_separation_m: 1.0}\n";
  const ExperimentSpec spec = experiment_from_yaml(config::Node::parse(text), kExperiments);
  for (std::size_t k = 0; k < spec.trials; ++k) {
    world::Scenario s;
    ASSERT_NO_THROW(s = trial_scenario(spec, k)) << "trial " << k;
    for (const world::DroneSpec& d : s.drones) {
      // The goal lies 5.65 m or more along the course, inside the box.
      const world::Vec3 along = d.start_position_m + 5.65 * d.pilot.direction;
      EXPECT_LE(std::abs(along.x()), 4.0 + 1e-9);
      EXPECT_LE(std::abs(along.y()), 4.0 + 1e-9);
    }
  }
}

}  // namespace
}  // namespace orcamesh::trial
