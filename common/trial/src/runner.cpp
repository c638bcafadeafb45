#include "orcamesh/trial/runner.hpp"

#include <chrono>
#include <ctime>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "orcamesh/world/pilot.hpp"
#include "orcamesh/world/pilot_node.hpp"

namespace orcamesh::trial {

using geometry::Vec3;

void TrialOptions::validate() const {
  pipeline.validate();
  delivery.validate();
  outcome.validate();
  if (!std::isfinite(preferred_rate_hz) || preferred_rate_hz <= 0.0 || preferred_rate_hz > 1000.0) {
    throw std::invalid_argument("TrialOptions.preferred_rate_hz: must be in (0, 1000]");
  }
  if (!std::isfinite(stop_after_pass_s) || stop_after_pass_s < 0.0) {
    throw std::invalid_argument("TrialOptions.stop_after_pass_s: must be finite and >= 0");
  }
  if (!std::isfinite(stop_distance_m) || stop_distance_m < 0.0) {
    throw std::invalid_argument("TrialOptions.stop_distance_m: must be finite and >= 0");
  }
}

namespace {

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Records what the mesh's logger would record of one drone's control path.
void record(const ControlPathEvents& e, scoring::DroneRecord& rec, TrialStats& stats) {
  for (const vision::DetectionFrame& f : e.frames) {
    ++stats.frames;
    stats.detections += f.detections.size();
  }
  for (const ControlPathEvents::Estimate& est : e.estimates) {
    for (std::size_t k = 0; k < est.states.tracks.size(); ++k) {
      const estimation::RelativeState& t = est.states.tracks[k];
      rec.estimates.push_back({est.states.stamp_s, t.drone, t.p_rel_world_m, t.v_rel_world_mps, est.measured[k]});
    }
  }
  for (const AvoidanceDecision& d : e.decisions) {
    rec.commands.push_back({d.stamp_s, d.v_preferred_mps, d.v_command_mps});
    for (const NeighbourDecision& n : d.neighbours) {
      rec.corrections.push_back({d.stamp_s, n.drone, n.constraint.u_mps, n.push_mps, n.constraint.in_velocity_obstacle});
    }
  }
  stats.commands += e.commands_at_vehicle.size();
}

}  // namespace

TrialResult run_trial(const world::Scenario& scenario, const TrialOptions& options) {
  options.validate();
  const auto wall0 = std::chrono::steady_clock::now();
  TrialResult result;
  result.seed = scenario.seed;
  world::World w(scenario);
  const std::size_t n = w.size();

  // The pilots' nodes, as orcamesh_pilot runs them: samples on the world clock's grid.
  std::vector<world::PilotNode> pilots;
  std::vector<std::string> names;
  for (const world::DroneSpec& d : scenario.drones) names.push_back(d.name);
  world::PilotNodeParams pilot_params;
  pilot_params.period_s = 1.0 / options.preferred_rate_hz;
  std::vector<std::unique_ptr<DroneControlPath>> paths(n);
  std::vector<std::vector<scoring::TruthSample>> truth(n);
  result.record.seed = scenario.seed;
  result.record.drones.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    pilots.emplace_back(world::make_scripted_pilot(scenario, i), world::watches_scene(scenario.drones[i].pilot.type),
                        names, pilot_params);
    if (scenario.drones[i].cooperative) {
      const PipelineParams params = make_pipeline_params(scenario, i, options.pipeline);
      const drone::NodeParams nodes = drone::make_node_params(params, options.pipeline.states_on,
                                                                   world::first_camera_rate_hz(scenario));
      // Each drone's delivery jitter is its own seeded stream (the scenario's seed, the drone).
      const std::uint64_t seed = scenario.seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull * (i + 1);
      paths[i] = std::make_unique<DroneControlPath>(params, nodes, options.delivery, seed);
    }
    result.record.drones[i].name = scenario.drones[i].name;
    result.record.drones[i].shape = scenario.body.contact;
  }

  const double h = 1.0 / scenario.physics_rate_hz;
  cv::Mat image;
  // Early stop bookkeeping per pair (i < j): closest distance and when.
  std::vector<double> closest(n * n, std::numeric_limits<double>::infinity());
  std::vector<double> closest_t(n * n, 0.0);

  while (w.time() < scenario.duration_s - 0.5 * h) {
    const world::StepReport rep = w.step(h);
    ++result.stats.physics_steps;
    const double t = w.time();

    if (rep.mocap_ticks > 0) {
      const world::MocapFrame& m = w.mocap();
      for (std::size_t i = 0; i < n && i < m.bodies.size(); ++i) {
        truth[i].push_back({m.stamp_s, m.bodies[i].p_world_m, m.bodies[i].v_world_mps});
      }
      if (options.stop_after_pass_s > 0.0 && n >= 2) {
        bool all_past = true;
        for (std::size_t i = 0; i < n; ++i) {
          for (std::size_t j = i + 1; j < n; ++j) {
            const double d = (m.bodies[j].p_world_m - m.bodies[i].p_world_m).norm();
            if (d < closest[i * n + j]) {
              closest[i * n + j] = d;
              closest_t[i * n + j] = t;
            }
            if (!(t - closest_t[i * n + j] > options.stop_after_pass_s && d > options.stop_distance_m &&
                  d > closest[i * n + j] + 0.5)) {
              all_past = false;
            }
          }
        }
        if (all_past) break;
      }
    }

    if (rep.odometry_ticks > 0) {
      for (std::size_t i = 0; i < n; ++i) {
        if (!paths[i]) continue;
        const world::OdometrySample& o = w.odometry(i);
        estimation::OdometrySample s;
        s.stamp_s = o.stamp_s;
        s.v_world_mps = o.v_world_est_mps;
        s.q_world_body = o.q_world_body_est;
        paths[i]->odometry(s);
      }
    }

    // The pilots watch motion capture (as the pilot service does on rt/world/mocap), each frame
    // as it is taken; a frame on the grid of their rate gives a sample. Nothing before the
    // first frame (seq 0 is an empty placeholder, not the world).
    if (rep.mocap_ticks > 0 && w.mocap().seq > 0) {
      const world::MocapFrame& m = w.mocap();
      for (std::size_t i = 0; i < n; ++i) {
        const std::optional<world::PilotSample> s = pilots[i].on_view(m.stamp_s, names, m.bodies, t);
        if (!s) continue;
        if (paths[i]) {
          paths[i]->preferred(s->v_world_mps, s->stamp_s);
        } else {
          // Non-cooperative: the pilot's velocity goes to the vehicle unchanged.
          w.set_command(i, s->stamp_s, s->v_world_mps);
          result.record.drones[i].commands.push_back({s->stamp_s, s->v_world_mps, s->v_world_mps});
        }
      }
    }

    if (rep.camera_ticks > 0) {
      const double cpu0 = thread_cpu_s();
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t c = 0; paths[i] && c < w.rig().size(); ++c) {
          if (!w.camera_due(i, c)) continue;
          const double stamp = w.render_camera(i, c, image);
          paths[i]->image(image, stamp, static_cast<int>(c));
        }
      }
      result.stats.render_cpu_s += thread_cpu_s() - cpu0;
    }

    for (std::size_t i = 0; i < n; ++i) {
      if (!paths[i]) continue;
      const double cpu0 = thread_cpu_s();
      const ControlPathEvents e = paths[i]->run_until(t);
      result.stats.onboard_cpu_s += thread_cpu_s() - cpu0;
      record(e, result.record.drones[i], result.stats);
      for (const auto& [stamp_s, v] : e.commands_at_vehicle) w.set_command(i, stamp_s, v);
      for (const auto& [stamp_s, rate] : e.yaw_rates_at_vehicle) w.set_yaw_rate_command(i, stamp_s, rate);
    }
  }

  for (std::size_t i = 0; i < n; ++i) result.record.drones[i].truth = scoring::Trajectory(std::move(truth[i]));
  result.world_collisions = w.collisions();
  result.stats.simulated_s = w.time();
  result.stats.late_commands = w.late_commands();
  if (n >= 2) result.pairs = scoring::score_trial(result.record, options.outcome);
  result.stats.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace orcamesh::trial
