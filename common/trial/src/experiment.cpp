#include "orcamesh/trial/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "orcamesh/config/config.hpp"
#include "orcamesh/drone/drone_setup.hpp"
#include "orcamesh/world/world.hpp"
#include "orcamesh/avoidance/keep_right.hpp"

namespace orcamesh::trial {

const char* to_string(ExperimentKind k) {
  switch (k) {
    case ExperimentKind::HeadOn: return "head_on";
    case ExperimentKind::NonCooperative: return "noncooperative";
    case ExperimentKind::ErrorVsDistance: return "error_vs_distance";
  }
  return "unknown";
}

void TrafficSpec::validate(std::size_t drones) const {
  if (!enabled) return;
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(box_min_m[a]) || !std::isfinite(box_max_m[a]) || box_max_m[a] < box_min_m[a]) {
      throw std::invalid_argument("traffic.box_max_m: must be finite and >= box_min_m on every axis");
    }
  }
  if (box_min_m.z() < 0.3) throw std::invalid_argument("traffic.box_min_m: z must be >= 0.3 m (above the floor)");
  if (!std::isfinite(min_start_separation_m) || min_start_separation_m <= 0.0 || min_start_separation_m > 20.0) {
    throw std::invalid_argument("traffic.min_start_separation_m: must be in (0, 20]");
  }
  const double dx = box_max_m.x() - box_min_m.x(), dy = box_max_m.y() - box_min_m.y();
  if (!std::isfinite(min_path_m) || min_path_m < 0.0 || min_path_m > 100.0 ||
      min_path_m > 0.5 * std::hypot(dx, dy)) {
    throw std::invalid_argument("traffic.min_path_m: must be in [0, 100] and at most half the box's horizontal diagonal");
  }
  if (!std::isfinite(speed_min_mps) || speed_min_mps < 0.1 || speed_min_mps > 5.0) {
    throw std::invalid_argument("traffic.speed_mps: the lower speed must be in [0.1, 5]");
  }
  if (!std::isfinite(speed_max_mps) || speed_max_mps < speed_min_mps || speed_max_mps > 5.0) {
    throw std::invalid_argument("traffic.speed_mps: the upper speed must be in [lower, 5]");
  }
  // Starts must fit: a disc of radius separation/2 per drone in the box's horizontal area
  // (with room to spare, so that rejection sampling ends quickly).
  const double r = 0.5 * min_start_separation_m;
  const double area = (dx + 2.0 * r) * (dy + 2.0 * r);
  if (static_cast<double>(drones) * 3.14159265358979 * r * r > 0.4 * area) {
    throw std::invalid_argument("traffic.min_start_separation_m: " + std::to_string(drones) +
                                " drones do not fit in the box at this separation (a bigger box or a smaller separation)");
  }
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
  traffic.validate(scenario.drones.size());
  if (traffic.enabled && (!start_offset_sigma_m.isZero() || speed_sigma_mps != 0.0)) {
    throw std::invalid_argument("traffic: replaces start_offset_sigma_m and speed_sigma_mps (the draw sets every start "
                                "and speed): leave them out");
  }
  pipeline.validate();
  outcome.validate();
  error_bins.validate();
}

namespace {

world::Vec3 vec3_of(const config::Node& n, std::string_view key) {
  const std::vector<double> v = n.get<std::vector<double>>(key);
  if (v.size() != 3) n.fail(key, "must be a list of 3 numbers (x, y, z)");
  for (double x : v) {
    if (!std::isfinite(x) || std::abs(x) > 1e4) n.fail(key, "each must be finite, |x| <= 1e4");
  }
  return world::Vec3(v[0], v[1], v[2]);
}

TrafficSpec traffic_from_yaml(const config::Node& n) {
  TrafficSpec t;
  t.enabled = true;
  if (n.has("box_min_m")) t.box_min_m = vec3_of(n, "box_min_m");
  if (n.has("box_max_m")) t.box_max_m = vec3_of(n, "box_max_m");
  t.min_start_separation_m = n.number_in("min_start_separation_m", t.min_start_separation_m, 1e-3, 20.0);
  t.min_path_m = n.number_in("min_path_m", t.min_path_m, 0.0, 100.0);
  if (n.has("speed_mps")) {
    const std::vector<double> v = n.get<std::vector<double>>("speed_mps");
    if (v.size() != 2) n.fail("speed_mps", "must be [lower, upper] (m/s)");
    t.speed_min_mps = v[0];
    t.speed_max_mps = v[1];
  }
  n.reject_unknown_keys();
  return t;
}

bool valid_option_name(const std::string& name) {
  if (name.empty() || name.size() > 32) return false;
  // A sensing option named like a passing rule would write the same folder as --passing-rule.
  if (avoidance::passing_rule_from_string(name)) return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

// Experiment names and geometries become folder names and CSV fields: [A-Za-z0-9_.-] only.
bool valid_label(const std::string& s) {
  if (s.empty() || s.size() > 128 || s == "." || s == "..") return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
           c == '-';
  });
}

}  // namespace

SensingOption load_sensing_file(const std::string& path, const world::CameraParams& camera) {
  const config::Node root = config::Node::load_file(path);
  SensingOption o;
  o.path = path;
  o.name = root.get<std::string>("name");
  if (!valid_option_name(o.name)) {
    root.fail("name", "must be 1-32 characters of [a-z0-9_] and not a passing rule's name, got '" + o.name + "'");
  }
  if (const auto r = root.optional_child("rig")) o.rig = world::rig_from_yaml(*r, camera);
  o.active_yaw = root.get_or<bool>("active_yaw", false);
  if (root.has("avoid_in_plane")) o.avoid_in_plane = root.get<bool>("avoid_in_plane");
  if (root.has("avoid_in_plane_always")) o.avoid_in_plane_always = root.get<bool>("avoid_in_plane_always");
  if (root.has("tag_normal_placement")) o.tag_normal_placement = root.get<bool>("tag_normal_placement");
  if (root.has("active_yaw_image_blindness")) {
    o.active_yaw_image_blindness = root.get<bool>("active_yaw_image_blindness");
  }
  for (const auto& [key, field] : {std::pair{"coasting_margin_sigmas", &o.coasting_margin_sigmas},
                                    std::pair{"coasting_margin_max_m", &o.coasting_margin_max_m}}) {
    if (root.has(key)) *field = root.number_in(key, 0.0, 10.0);
  }
  root.reject_unknown_keys();
  return o;
}

void SensingOption::apply_to(drone::PipelineConfig& pipeline) const {
  pipeline.active_yaw = active_yaw;
  if (avoid_in_plane) pipeline.avoid_in_plane = *avoid_in_plane;
  if (avoid_in_plane_always) pipeline.avoid_in_plane_always = *avoid_in_plane_always;
  if (tag_normal_placement) pipeline.tag_normal_placement = *tag_normal_placement;
  if (active_yaw_image_blindness) pipeline.active_yaw_image_blindness = *active_yaw_image_blindness;
  if (coasting_margin_sigmas) pipeline.coasting_margin_sigmas = *coasting_margin_sigmas;
  if (coasting_margin_max_m) pipeline.coasting_margin_max_m = *coasting_margin_max_m;
}

void apply_sensing(ExperimentSpec& spec, const SensingOption& option) {
  world::validate_rig(option.rig);
  spec.scenario.rig = option.rig;
  option.apply_to(spec.pipeline);
  spec.sensing = option.name;
  spec.sensing_path = option.path;
  spec.name += "-" + option.name;
  spec.validate();
}

void apply_passing_rule(ExperimentSpec& spec, avoidance::PassingRule rule) {
  spec.pipeline.passing_rule = rule;
  spec.name += std::string("-") + avoidance::to_string(rule);
}

std::string sensing_label(const ExperimentSpec& spec) {
  if (!spec.sensing.empty()) return spec.sensing;
  std::string label;
  for (const world::RigCamera& c : spec.scenario.rig) label += (label.empty() ? "" : "+") + c.name;
  if (spec.pipeline.active_yaw) return label.empty() ? "active_yaw" : label + "+active_yaw";
  return label.empty() ? "paper" : label;
}

std::string avoidance_label(const ExperimentSpec& spec) {
  return spec.pipeline.passing_rule == avoidance::PassingRule::kKeepRight ? "keep right" : "plain";
}

ExperimentSpec experiment_from_yaml(const config::Node& root, const std::string& base_dir) {
  ExperimentSpec s;
  const config::Node e = root.child("experiment");
  s.name = e.get<std::string>("name");
  if (!valid_label(s.name)) e.fail("name", "must be 1-128 characters of [A-Za-z0-9_.-], got '" + s.name + "'");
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
  s.geometry = e.get_or<std::string>("geometry", s.name);
  if (!valid_label(s.geometry)) {
    e.fail("geometry", "must be 1-128 characters of [A-Za-z0-9_.-], got '" + s.geometry + "'");
  }
  if (const auto t = root.optional_child("traffic")) s.traffic = traffic_from_yaml(*t);

  if (const auto p = root.optional_child("pipeline")) s.pipeline = drone::pipeline_config_from_yaml(*p);
  if (root.has("sensing")) {
    std::filesystem::path fp = root.get<std::string>("sensing");
    if (fp.is_relative()) fp = std::filesystem::path(base_dir) / fp;
    SensingOption option;
    try {
      option = load_sensing_file(fp.lexically_normal().string(), s.scenario.camera);
    } catch (const config::ConfigError&) {
      throw;
    } catch (const std::exception& ex) {
      root.fail("sensing", std::string("cannot load '") + fp.string() + "': " + ex.what());
    }
    // The file names the sensing it flies: no "-<option>" suffix here (apply_sensing adds one).
    s.scenario.rig = option.rig;
    option.apply_to(s.pipeline);
    s.sensing = option.name;
    s.sensing_path = option.path;
  }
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

namespace {

// Rejection sampling, bounded: the box was checked to hold the drones (TrafficSpec::validate),
// so a draw that cannot place them in 10000 tries each means a degenerate box.
void draw_traffic(const TrafficSpec& t, world::Scenario& s, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto in_box = [&]() {
    return world::Vec3(uniform(t.box_min_m.x(), std::nextafter(t.box_max_m.x(), 1e9)),
                       uniform(t.box_min_m.y(), std::nextafter(t.box_max_m.y(), 1e9)),
                       uniform(t.box_min_m.z(), std::nextafter(t.box_max_m.z(), 1e9)));
  };
  // A start is drawn apart from the others; then goals until one is far enough. A start too
  // near the box's centre may have no goal that far (min_path_m is at most half the diagonal,
  // so the corners always have one): after kGoalTries goals the start is drawn again.
  constexpr int kStartTries = 10000, kGoalTries = 200;
  std::vector<world::Vec3> starts;
  for (world::DroneSpec& d : s.drones) {
    auto too_close = [&](const world::Vec3& p) {
      return std::any_of(starts.begin(), starts.end(),
                         [&](const world::Vec3& q) { return (p - q).norm() < t.min_start_separation_m; });
    };
    auto far_enough = [&](const world::Vec3& a, const world::Vec3& b) {
      return std::hypot(b.x() - a.x(), b.y() - a.y()) >= std::max(t.min_path_m, 1e-3);
    };
    std::optional<std::pair<world::Vec3, world::Vec3>> drawn;
    for (int tries = 0; !drawn && tries < kStartTries; ++tries) {
      const world::Vec3 start = in_box();
      if (too_close(start)) continue;
      for (int g = 0; g < kGoalTries; ++g) {
        const world::Vec3 goal = in_box();
        if (far_enough(start, goal)) {
          drawn.emplace(start, goal);
          break;
        }
      }
    }
    if (!drawn) throw std::runtime_error("traffic: cannot place " + d.name + " apart from the others with a goal");
    const auto& [start, goal] = *drawn;
    starts.push_back(start);
    const world::Vec3 course(goal.x() - start.x(), goal.y() - start.y(), 0.0);
    d.start_position_m = start;
    d.start_yaw_rad = std::atan2(course.y(), course.x());
    d.pilot.type = world::PilotSpec::Type::straight;
    d.pilot.direction = course.normalized();
    d.pilot.speed_mps = uniform(t.speed_min_mps, std::nextafter(t.speed_max_mps, 1e9));
    d.pilot.altitude_m = -1.0;  // holds its start altitude
  }
}

}  // namespace

world::Scenario trial_scenario(const ExperimentSpec& spec, std::size_t k) {
  if (k >= spec.trials) {
    throw std::out_of_range("trial_scenario: trial " + std::to_string(k) + " of " + std::to_string(spec.trials));
  }
  world::Scenario s = spec.scenario;
  s.seed = spec.first_seed + k;
  // The variation has its own stream of the trial seed, apart from the world's streams.
  std::mt19937_64 rng(world::derive_seed(s.seed, 0x7269616cULL));
  std::normal_distribution<double> unit(0.0, 1.0);
  if (spec.traffic.enabled) {
    draw_traffic(spec.traffic, s, world::derive_seed(s.seed, 0x74726166ULL));
    return s;
  }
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
