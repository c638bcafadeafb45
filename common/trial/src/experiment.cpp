#include "orcamesh/trial/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include "orcamesh/config/config.hpp"
#include "orcamesh/drone/drone_setup.hpp"
#include "orcamesh/world/world.hpp"

namespace orcamesh::trial {

const char* to_string(ExperimentKind k) {
  switch (k) {
    case ExperimentKind::HeadOn: return "head_on";
    case ExperimentKind::NonCooperative: return "noncooperative";
    case ExperimentKind::ErrorVsDistance: return "error_vs_distance";
  }
  return "unknown";
}

void ExperimentSpec::validate() const {
  if (name.empty()) throw std::invalid_argument("ExperimentSpec.name: must not be empty");
  if (trials < 1) throw std::invalid_argument("ExperimentSpec.trials: must be >= 1");
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(start_offset_sigma_m[a]) || start_offset_sigma_m[a] < 0.0 || start_offset_sigma_m[a] > 5.0) {
      throw std::invalid_argument("ExperimentSpec.start_offset_sigma_m: each must be in [0, 5]");
    }
  }
  if (!std::isfinite(speed_sigma_mps) || speed_sigma_mps < 0.0 || speed_sigma_mps > 2.0) {
    throw std::invalid_argument("ExperimentSpec.speed_sigma_mps: must be in [0, 2]");
  }
  scenario.validate();
  pipeline.validate();
  outcome.validate();
  error_bins.validate();
}

ExperimentSpec experiment_from_yaml(const config::Node& root, const std::string& base_dir) {
  ExperimentSpec s;
  const config::Node e = root.child("experiment");
  s.name = e.get<std::string>("name");
  if (s.name.empty() || s.name.find('/') != std::string::npos) e.fail("name", "must be a non-empty file name");
  const std::string kind = e.get_or<std::string>("kind", "head_on");
  if (kind == "head_on") {
    s.kind = ExperimentKind::HeadOn;
  } else if (kind == "noncooperative") {
    s.kind = ExperimentKind::NonCooperative;
  } else if (kind == "error_vs_distance") {
    s.kind = ExperimentKind::ErrorVsDistance;
  } else {
    e.fail("kind", "must be head_on, noncooperative or error_vs_distance, got '" + kind + "'");
  }
  std::filesystem::path sp = e.get<std::string>("scenario");
  if (sp.is_relative()) sp = std::filesystem::path(base_dir) / sp;
  s.scenario_path = sp.lexically_normal().string();
  s.trials = static_cast<std::size_t>(e.number_in("trials", 1.0, 1e6));
  s.first_seed = static_cast<std::uint64_t>(e.number_in("first_seed", 1.0, 0.0, 1e15));
  if (e.has("start_offset_sigma_m")) {
    const std::vector<double> v = e.get<std::vector<double>>("start_offset_sigma_m");
    if (v.size() != 3) e.fail("start_offset_sigma_m", "must be a list of 3 numbers (x, y, z)");
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(v[a]) || v[a] < 0.0 || v[a] > 5.0) e.fail("start_offset_sigma_m", "each must be in [0, 5]");
      s.start_offset_sigma_m[a] = v[a];
    }
  }
  s.speed_sigma_mps = e.number_in("speed_sigma_mps", 0.0, 0.0, 2.0);
  s.stop_after_pass_s = e.number_in("stop_after_pass_s", 0.0, 0.0, 1e4);
  try {
    s.scenario = world::load_scenario_file(s.scenario_path);
  } catch (const config::ConfigError&) {
    throw;
  } catch (const std::exception& ex) {
    e.fail("scenario", std::string("cannot load '") + s.scenario_path + "': " + ex.what());
  }
  if (e.has("duration_s")) s.scenario.duration_s = e.number_in("duration_s", 1e-3, 1e4);

  if (const auto p = root.optional_child("pipeline")) s.pipeline = drone::pipeline_config_from_yaml(*p);
  if (const auto d = root.optional_child("delivery")) s.delivery = delivery_params_from_yaml(*d);
  if (const auto sc = root.optional_child("scoring")) {
    if (const auto o = sc->optional_child("outcome")) {
      s.outcome.min_measured_estimates =
          static_cast<std::size_t>(o->number_in("min_measured_estimates", 3.0, 1.0, 1e6));
      s.outcome.u_active_mps = o->number_in("u_active_mps", s.outcome.u_active_mps, 1e-6, 100.0);
      s.outcome.min_cosine = o->number_in("min_cosine", s.outcome.min_cosine, 0.0, 0.999);
      s.outcome.min_dance_duration_s = o->number_in("min_dance_duration_s", s.outcome.min_dance_duration_s, 0.0, 100.0);
      s.outcome.max_hold_s = o->number_in("max_hold_s", s.outcome.max_hold_s, 1e-6, 100.0);
      const std::string test = o->get_or<std::string>("test", "full_dot");
      if (test == "full_dot") {
        s.outcome.test = scoring::DanceTest::FullDot;
      } else if (test == "lateral") {
        s.outcome.test = scoring::DanceTest::Lateral;
      } else {
        o->fail("test", "must be full_dot or lateral, got '" + test + "'");
      }
    }
    if (const auto b = sc->optional_child("error_bins")) {
      s.error_bins.min_distance_m = b->number_in("min_distance_m", s.error_bins.min_distance_m, 0.0, 1e4);
      s.error_bins.bin_width_m = b->number_in("bin_width_m", s.error_bins.bin_width_m, 1e-6, 1e4);
      s.error_bins.bin_count = static_cast<std::size_t>(b->number_in("bin_count", 16.0, 1.0, 1e4));
      s.error_bins.include_coasting = b->get_or<bool>("include_coasting", false);
    }
  }
  root.reject_unknown_keys();
  try {
    s.validate();
  } catch (const std::invalid_argument& ex) {
    e.fail("", ex.what());
  }
  return s;
}

ExperimentSpec load_experiment_file(const std::string& path) {
  const config::Node root = config::Node::load_file(path);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  return experiment_from_yaml(root, dir.empty() ? std::string(".") : dir.string());
}

world::Scenario trial_scenario(const ExperimentSpec& spec, std::size_t k) {
  if (k >= spec.trials) {
    throw std::out_of_range("trial_scenario: trial " + std::to_string(k) + " of " + std::to_string(spec.trials));
  }
  world::Scenario s = spec.scenario;
  s.seed = spec.first_seed + k;
  // The variation has its own stream of the trial seed, apart from the world's streams.
  std::mt19937_64 rng(world::derive_seed(s.seed, 0x7269616cULL));
  std::normal_distribution<double> unit(0.0, 1.0);
  for (world::DroneSpec& d : s.drones) {
    for (int a = 0; a < 3; ++a) d.start_position_m[a] += spec.start_offset_sigma_m[a] * unit(rng);
    d.start_position_m.z() = std::max(0.3, d.start_position_m.z());
    const double dv = spec.speed_sigma_mps * unit(rng);
    if (d.pilot.type == world::PilotSpec::Type::straight || d.pilot.type == world::PilotSpec::Type::malicious) {
      d.pilot.speed_mps = std::max(0.1, d.pilot.speed_mps + dv);
    }
  }
  return s;
}

std::string trial_scenario_yaml(const ExperimentSpec& spec, std::size_t k) {
  std::string text = "# Trial " + std::to_string(k) + " of experiment " + spec.name + " (seed " +
                     std::to_string(spec.first_seed + k) + "), written by orcamesh_experiments --write-trial:\n" +
                     "# the plain scenario every process of a mesh trial reads.\n";
  return text + drone::scenario_file_yaml(trial_scenario(spec, k), spec.pipeline);
}

void write_trial_scenario(const ExperimentSpec& spec, std::size_t k, const std::string& path) {
  const std::string text = trial_scenario_yaml(spec, k);
  std::ofstream out(path, std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("write_trial_scenario: cannot write " + path);
}

}  // namespace orcamesh::trial
