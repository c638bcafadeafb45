// Diagnostic: one experiment trial flown in process (the real pipeline), and for each contact
// episode the two drones' estimates of each other against truth in the seconds before it.
//   orcamesh_trace_contacts EXPERIMENT.yaml --trial K [--trials N] [--sensing FILE] [--passing-rule RULE]
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "orcamesh/trial/experiment.hpp"
#include "orcamesh/trial/runner.hpp"
#include "orcamesh/vision/frame_memory.hpp"
#include "orcamesh/world/world.hpp"

using namespace orcamesh;
using geometry::Vec3;

namespace {

int run(int argc, char** argv) {
  CLI::App app{"trace contacts"};
  std::string file, sensing, rule = "keep_right";
  std::size_t k = 0;
  double window = 2.0, step = 0.1;
  app.add_option("experiment", file)->required();
  app.add_option("--trial", k);
  std::size_t trials_override = 0;
  app.add_option("--trials", trials_override,
                 "the batch's N trials instead of the file's count, as orcamesh_experiments --trials (trial K of a "
                 "Monte Carlo batch)")
      ->check(CLI::PositiveNumber);
  app.add_option("--sensing", sensing);
  app.add_option("--passing-rule", rule)->check(CLI::IsMember({"plain", "keep_right"}));
  app.add_option("--window", window)->check(CLI::PositiveNumber);
  app.add_option("--step", step)->check(CLI::PositiveNumber);
  bool glare_only = false;
  app.add_flag("--glare-only", glare_only);
  bool all_targets = false;
  app.add_flag("--all-targets", all_targets,
               "also print, at each step, the velocity error of the observer's every other fresh track "
               "(tells a track's error from the observer's own velocity)");
  CLI11_PARSE(app, argc, argv);
  trial::ExperimentSpec spec = trial::load_experiment_file(file);
  if (trials_override > 0) spec.trials = trials_override;
  if (!sensing.empty()) trial::apply_sensing(spec, trial::load_sensing_file(sensing, spec.scenario.camera));
  trial::apply_passing_rule(spec, *avoidance::passing_rule_from_string(rule));
  trial::TrialOptions topt;
  topt.pipeline = spec.pipeline;
  topt.delivery = spec.delivery;
  topt.outcome = spec.outcome;
  topt.stop_after_pass_s = spec.stop_after_pass_s;
  const world::Scenario sc = trial::trial_scenario(spec, k);
  {
    world::World w(sc);
    for (std::size_t i = 0; i < w.size(); ++i)
      for (std::size_t c = 0; c < w.rig().size(); ++c)
        if (w.camera_glare(i, c) > 0) std::printf("backlit: %s camera %zu glare %.2f\n", w.name(i).c_str(), c, w.camera_glare(i, c));
  }
  if (glare_only) return 0;
  const trial::TrialResult r = trial::run_trial(sc, topt);
  std::printf("trial %zu seed %llu contacts %zu\n", k, (unsigned long long)sc.seed, r.world_collisions.size());
  for (const auto& c : r.world_collisions) {
    const auto& A = r.record.drones[c.a];
    const auto& B = r.record.drones[c.b];
    std::printf("contact %s-%s start %.3f depth %.3f\n", A.name.c_str(), B.name.c_str(), c.start_s, c.max_depth_m);
    for (double dt : {-2.0, -1.0}) {
      std::printf(" positions at %.2f:", c.start_s + dt);
      for (const auto& D : r.record.drones) {
        const auto s = D.truth.at(c.start_s + dt);
        if (s) std::printf(" %s(%.2f %.2f %.2f)", D.name.c_str(), s->p_world_m.x(), s->p_world_m.y(), s->p_world_m.z());
      }
      std::printf("\n");
    }
    for (int side = 0; side < 2; ++side) {
      const auto& O = side == 0 ? A : B;
      const auto& T = side == 0 ? B : A;
      std::printf(" %s about %s:\n", O.name.c_str(), T.name.c_str());
      for (double t = c.start_s - window; t <= c.start_s + 0.05; t += step) {
        // latest estimate of T at or before t, and the latest measured one
        const scoring::RelativeEstimate* last = nullptr;
        double last_meas = -1;
        for (const auto& e : O.estimates) {
          if (e.stamp_s > t) break;
          if (e.target != T.name) continue;
          last = &e;
          if (e.measured) last_meas = e.stamp_s;
        }
        const auto to = O.truth.at(t), tt = T.truth.at(t);
        if (!to || !tt) continue;
        const Vec3 p = tt->p_world_m - to->p_world_m, v = tt->v_world_mps - to->v_world_mps;
        const scoring::CommandSample* cmd = nullptr;
        for (const auto& cs : O.commands) { if (cs.stamp_s > t) break; cmd = &cs; }
        if (!last || t - last->stamp_s > 0.5) {
          std::printf("  t %.2f true p (%.2f %.2f %.2f) |p| %.2f  NO TRACK\n", t, p.x(), p.y(), p.z(), p.norm());
          continue;
        }
        const Vec3 ep = last->p_rel_m - p, ev = last->v_rel_mps - v;
        if (all_targets) {
          for (const auto& U : r.record.drones) {
            if (U.name == O.name) continue;
            const scoring::RelativeEstimate* lu = nullptr;
            for (const auto& e : O.estimates) { if (e.stamp_s > t) break; if (e.target == U.name) lu = &e; }
            const auto tu = U.truth.at(t);
            if (!lu || !tu || t - lu->stamp_s > 0.2) continue;
            const Vec3 evu = lu->v_rel_mps - (tu->v_world_mps - to->v_world_mps);
            std::printf("     [%s ev (%.2f %.2f %.2f)]", U.name.c_str(), evu.x(), evu.y(), evu.z());
          }
          std::printf("\n");
        }
        std::printf("  t %.2f |p| %.2f pz %.2f  est_err p (%.2f %.2f %.2f) v (%.2f %.2f %.2f) |v_true| %.2f age_meas %.2f  vown (%.2f %.2f %.2f) cmd (%.2f %.2f %.2f)\n",
                    t, p.norm(), p.z(), ep.x(), ep.y(), ep.z(), ev.x(), ev.y(), ev.z(), v.norm(),
                    last_meas < 0 ? 99.0 : t - last_meas, to->v_world_mps.x(), to->v_world_mps.y(), to->v_world_mps.z(),
                    cmd ? cmd->v_command_mps.x() : 0.0, cmd ? cmd->v_command_mps.y() : 0.0, cmd ? cmd->v_command_mps.z() : 0.0);
      }
    }
  }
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
