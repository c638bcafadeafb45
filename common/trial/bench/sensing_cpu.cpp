// orcamesh_sensing_cpu: what each sensing option costs a drone on board, in process.
//
// Runs the first --trials trials of each experiment file (in this thread, one after the other)
// and prints, per experiment: the rig's cameras, active yaw on/off, frames detected per drone
// per second, and the on-board CPU per drone — the thread CPU time of every rig camera's
// detector node, the estimator and the avoidance node (trial::TrialStats::onboard_cpu_s) per
// drone per simulated second, i.e. the share of one core a drone needs in real time — beside
// the simulator's rendering time per drone (not on board). A figure of this machine at the
// time it runs: run it alone (nice, with nothing else busy) for a clean number.
//
//   orcamesh_sensing_cpu deploy/scenarios/experiments/crossing_90{,_rig,_active_yaw}.yaml --trials 3
//   orcamesh_sensing_cpu deploy/scenarios/experiments/swap_8.yaml --sensing deploy/scenarios/sensing/*.yaml
// With --sensing, each experiment runs once per sensing option (trial::apply_sensing) instead
// of with its own sensing.
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "orcamesh/trial/experiment.hpp"
#include "orcamesh/trial/runner.hpp"
#include "orcamesh/vision/frame_memory.hpp"
#include "orcamesh/world/rig.hpp"

namespace trial = orcamesh::trial;

int main(int argc, char** argv) {
  CLI::App app{"orcamesh_sensing_cpu: on-board CPU per drone of each sensing option (in process)"};
  std::vector<std::string> files;
  std::size_t trials = 3;
  app.add_option("experiments", files, "experiment files")->required();
  app.add_option("--trials", trials, "trials of each experiment (its first ones)")->check(CLI::Range(1, 1000));
  std::vector<std::string> sensing_files;
  app.add_option("--sensing", sensing_files, "sensing option files: run each experiment with each of them");
  CLI11_PARSE(app, argc, argv);
  orcamesh::vision::keep_frame_memory();  // frame loops reuse their buffers (frame_memory.hpp)
  try {
    std::printf("%-40s %7s %10s %7s %12s %18s %16s\n", "experiment", "cameras", "active_yaw", "drones",
                "frames/s/dr", "onboard_cpu_ms/s/dr", "render_ms/s/dr");
    std::vector<trial::ExperimentSpec> specs;
    for (const std::string& f : files) {
      const trial::ExperimentSpec base = trial::load_experiment_file(f);
      if (sensing_files.empty()) specs.push_back(base);
      for (const std::string& sf : sensing_files) {
        trial::ExperimentSpec spec = base;
        trial::apply_sensing(spec, trial::load_sensing_file(sf, spec.scenario.camera));
        specs.push_back(spec);
      }
    }
    for (const trial::ExperimentSpec& spec : specs) {
      trial::TrialOptions opt;
      opt.pipeline = spec.pipeline;
      opt.delivery = spec.delivery;
      opt.outcome = spec.outcome;
      opt.stop_after_pass_s = spec.stop_after_pass_s;
      double drone_s = 0.0, onboard_s = 0.0, render_s = 0.0, frames = 0.0;
      std::size_t drones = 0;
      for (std::size_t k = 0; k < std::min(trials, spec.trials); ++k) {
        const orcamesh::world::Scenario s = trial::trial_scenario(spec, k);
        const trial::TrialResult r = trial::run_trial(s, opt);
        drones = s.drones.size();
        drone_s += r.stats.simulated_s * static_cast<double>(drones);
        onboard_s += r.stats.onboard_cpu_s;
        render_s += r.stats.render_cpu_s;
        frames += static_cast<double>(r.stats.frames);
      }
      std::printf("%-40s %7zu %10s %7zu %12.1f %18.2f %16.2f\n", spec.name.c_str(),
                  orcamesh::world::rig_of(spec.scenario).size(), spec.pipeline.active_yaw ? "on" : "off", drones,
                  frames / drone_s, 1e3 * onboard_s / drone_s, 1e3 * render_s / drone_s);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orcamesh_sensing_cpu: %s\n", e.what());
    return 1;
  }
}
