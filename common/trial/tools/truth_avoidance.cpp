// Diagnostic: an experiment's trials flown with perfect sensing. The world (dynamics, pilots)
// as the runner flies it, but each drone's avoidance core is given the true relative states of
// every other drone (motion capture, no camera, no estimator) at the camera rate, and its own
// true velocity or its odometry. What collides here is the avoidance and the vehicle's
// dynamics, not sensing. Prints per trial: contacts, smallest normalised distance, infeasible
// updates, and for every contact what the two drones' avoidance did in the second before it.
//
//   orcamesh_truth_avoidance EXPERIMENT.yaml [--passing-rule keep_right] [--trials N]
//       [--first K] [--fast-vehicle] [--odometry] [--in-plane] [--verbose]
// (Issue 15: swap_8 keep right, seeds 1-30: 0 trials with contact, smallest normalised distance
// 1.44, against 8 of 30 with the cameras: the contacts come from sensing, not ORCA or the lag.)

#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "orcamesh/avoidance/avoidance.hpp"
#include "orcamesh/drone/pipeline_params.hpp"
#include "orcamesh/geometry/geometry.hpp"
#include "orcamesh/trial/experiment.hpp"
#include "orcamesh/vision/frame_memory.hpp"
#include "orcamesh/world/pilot.hpp"
#include "orcamesh/world/pilot_node.hpp"
#include "orcamesh/world/world.hpp"

using namespace orcamesh;
using geometry::Vec3;

namespace {

int run(int argc, char** argv) {
  CLI::App app{"Fly an experiment's trials with true relative states (no camera)"};
  std::string file, rule_text = "keep_right";
  std::size_t trials = 10, first = 0;
  bool fast = false, verbose = false, odometry = false;
  app.add_option("experiment", file)->required();
  app.add_option("--passing-rule", rule_text)->check(CLI::IsMember({"plain", "keep_right"}));
  app.add_option("--trials", trials);
  app.add_option("--first", first, "first trial index (0-based)");
  app.add_flag("--fast-vehicle", fast, "near-instant velocity tracking (gain 20/s, tilt 0.6, tau 0.01)");
  app.add_flag("--odometry", odometry, "own velocity from odometry instead of truth");
  app.add_flag("--verbose", verbose);
  bool in_plane = false;
  app.add_flag("--in-plane", in_plane, "fly with the pipeline's avoid_in_plane");
  CLI11_PARSE(app, argc, argv);

  trial::ExperimentSpec spec = trial::load_experiment_file(file);
  trial::apply_passing_rule(spec, *avoidance::passing_rule_from_string(rule_text));
  spec.trials = std::max(spec.trials, first + trials);
  if (in_plane) spec.pipeline.avoid_in_plane = true;
  std::size_t contact_trials = 0;
  double worst = std::numeric_limits<double>::infinity();
  for (std::size_t k = first; k < first + trials; ++k) {
    world::Scenario sc = trial::trial_scenario(spec, k);
    if (fast) {
      sc.dynamics.velocity_gain_per_s = 20.0;
      sc.dynamics.tilt_max_rad = 0.6;
      sc.dynamics.attitude_time_constant_s = 0.01;
      sc.dynamics.vertical_time_constant_s = 0.05;
      sc.dynamics.vz_max_mps = 3.0;
    }
    world::World w(sc);
    const std::size_t n = w.size();
    std::vector<std::string> names;
    for (const auto& d : sc.drones) names.push_back(d.name);
    std::vector<world::PilotNode> pilots;
    std::vector<avoidance::AvoidanceCore> cores;
    world::PilotNodeParams pp;
    pp.period_s = 0.05;
    for (std::size_t i = 0; i < n; ++i) {
      pilots.emplace_back(world::make_scripted_pilot(sc, i), world::watches_scene(sc.drones[i].pilot.type), names, pp);
      cores.emplace_back(drone::make_pipeline_params(sc, i, spec.pipeline).avoidance);
    }
    const geometry::Ellipsoid contact2 = geometry::minkowski_bound(sc.body.contact, sc.body.contact);
    const geometry::Ellipsoid orca2 = geometry::minkowski_bound(spec.pipeline.orca_shape, spec.pipeline.orca_shape);
    std::vector<double> min_norm(n * n, 1e9);
    const double h = 1.0 / sc.physics_rate_hz;
    const double cam_dt = 1.0 / world::first_camera_rate_hz(sc);
    double next_cam = cam_dt;
    std::uint64_t infeasible = 0, updates = 0;
    double min_orca_norm = 1e9;
    // per drone: log of (t, feasible, violation, |cmd - v|)
    struct Log { double t; bool feasible; double viol; Vec3 v; Vec3 cmd; Vec3 pref; };
    std::vector<std::vector<Log>> logs(n);
    while (w.time() < sc.duration_s - 0.5 * h) {
      const world::StepReport rep = w.step(h);
      const double t = w.time();
      const world::MocapFrame& m = w.mocap();
      if (rep.mocap_ticks > 0 && m.seq > 0) {
        for (std::size_t i = 0; i < n; ++i) {
          auto s = pilots[i].on_view(m.stamp_s, names, m.bodies, t);
          if (s) cores[i].on_preferred({s->stamp_s, s->v_world_mps});
        }
      }
      const auto& tr = w.truth();
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
          const double d = geometry::normalized_distance(tr[j].p_world_m - tr[i].p_world_m, contact2);
          min_norm[i * n + j] = std::min(min_norm[i * n + j], d);
          min_orca_norm = std::min(min_orca_norm, geometry::normalized_distance(tr[j].p_world_m - tr[i].p_world_m, orca2));
        }
      if (t + 1e-9 >= next_cam) {
        next_cam += cam_dt;
        for (std::size_t i = 0; i < n; ++i) {
          const Vec3 v_own = odometry ? w.odometry(i).v_world_est_mps : tr[i].v_world_mps;
          cores[i].on_odometry({t, v_own});
          avoidance::RelativeStates rs;
          rs.stamp_s = t;
          for (std::size_t j = 0; j < n; ++j) {
            if (j == i) continue;
            avoidance::RelativeTrack tk;
            tk.drone = names[j];
            tk.p_rel_world_m = tr[j].p_world_m - tr[i].p_world_m;
            tk.v_rel_world_mps = tr[j].v_world_mps - v_own;
            tk.covariance = avoidance::Mat6::Identity() * 1e-4;
            rs.tracks.push_back(tk);
          }
          cores[i].on_relative_states(rs);
          const avoidance::Decision d = cores[i].update(t);
          ++updates;
          if (d.mode == avoidance::Mode::kAvoiding && !d.feasible) ++infeasible;
          logs[i].push_back({t, d.feasible, d.largest_violation_mps, tr[i].v_world_mps, d.cmd_velocity_mps,
                             d.orca_preferred_velocity_mps});
          w.set_command(i, t, d.cmd_velocity_mps);
        }
      }
    }
    double tmin = 1e9;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) tmin = std::min(tmin, min_norm[i * n + j]);
    worst = std::min(worst, tmin);
    const auto& cols = w.collisions();
    if (!cols.empty()) ++contact_trials;
    std::printf("trial %zu seed %llu: contacts %zu min_norm %.3f min_orca_norm %.3f infeasible %llu/%llu\n", k,
                static_cast<unsigned long long>(sc.seed), cols.size(), tmin, min_orca_norm,
                static_cast<unsigned long long>(infeasible), static_cast<unsigned long long>(updates));
    for (const auto& c : cols) {
      std::printf("   contact %s-%s at %.2f s depth %.3f\n", names[c.a].c_str(), names[c.b].c_str(), c.start_s,
                  c.max_depth_m);
      if (!verbose) continue;
      for (std::size_t who : {c.a, c.b}) {
        for (const Log& l : logs[who]) {
          if (l.t < c.start_s - 1.5 || l.t > c.start_s + 0.05) continue;
          std::printf("     %s t %.3f feas %d viol %.3f v (%.2f %.2f %.2f) cmd (%.2f %.2f %.2f) pref (%.2f %.2f %.2f)\n",
                      names[who].c_str(), l.t, l.feasible, l.viol, l.v.x(), l.v.y(), l.v.z(), l.cmd.x(), l.cmd.y(),
                      l.cmd.z(), l.pref.x(), l.pref.y(), l.pref.z());
        }
      }
    }
    std::fflush(stdout);
  }
  std::printf("SUMMARY: %zu of %zu trials with contact, smallest normalised distance %.3f\n", contact_trials, trials,
              worst);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  orcamesh::vision::keep_frame_memory();  // frame loops reuse their buffers (frame_memory.hpp)
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // a bad experiment, sensing or scenario file names its key
    std::cerr << argv[0] << ": " << e.what() << "\n";
    return 2;
  }
}
