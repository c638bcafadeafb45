// orcamesh_estimator: one drone's relative-state estimator (the paper's Kalman filter) on the
// mesh. A shell: options, participant, node::EstimatorNode (every decision about time), run
// (src/estimator_loop.hpp: the endpoints and the worker), report.
//
//   reads  rt/<drone>/detections, odometry, cmd_velocity; writes rt/<drone>/relative_states
// Only its own drone's topics: a drone knows of the others only through its camera.
// When it publishes, withholds, and what a lost input does: node/estimator_node.hpp and the
// timing contract node/timing.hpp (--states-on inputs: after every applied frame and odometry
// sample, 90 Hz; frames: after every applied frame, 30 Hz, and on odometry only while frames are
// missing). Final line: node::CountersLine.
#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "orcamesh/drone/drone_setup.hpp"
#include "orcamesh/drone/node_params.hpp"
#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/node/counters.hpp"
#include "src/estimator_loop.hpp"

namespace mesh = orcamesh::mesh;
namespace node = orcamesh::node;

int main(int argc, char** argv) {
  CLI::App app{"orcamesh_estimator: relative-state EKF of one drone (core estimation::RelativeEstimator, node\n"
               "node::EstimatorNode). Reads rt/<drone>/detections, odometry, cmd_velocity; writes\n"
               "rt/<drone>/relative_states. Parameters from --scenario (as the in-process runner), timing from\n"
               "node/timing.hpp; odometry lost -> states withheld (the avoidance then hovers)."};
  std::string states_on;
  app.add_option("--states-on", states_on,
                 "inputs (after every applied frame and odometry sample) or frames (every applied frame; odometry "
                 "too while frames are missing); default: the scenario's pipeline.states_on")
      ->check(CLI::IsMember({"inputs", "frames"}));
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  int rt_priority = 0;
  mesh::add_rt_priority_option(app, rt_priority);
  orcamesh::drone::DroneSetupOptions setup_options;
  setup_options.add_to(app);
  CLI11_PARSE(app, argc, argv);
  try {
    spdlog::set_default_logger(spdlog::stderr_color_mt("estimator"));  // stdout: the counters line only
    auto& stop = mesh::ShutdownSignal::install();
    const mesh::MeshConfig cfg = mesh_options.resolve();
    if (const auto& file = mesh_options.config_file()) file->reject_unknown_keys();  // mesh: only
    const orcamesh::drone::DroneSetup setup = setup_options.load(cfg.drone);
    const node::StatesOn on = states_on.empty() ? setup.pipeline.states_on
                              : states_on == "frames" ? node::StatesOn::kFrames : node::StatesOn::kInputs;
    const auto params = orcamesh::drone::make_node_params(setup.params, on, orcamesh::world::first_camera_rate_hz(setup.scenario));
    node::EstimatorNode est(params.estimator);
    mesh::apply_rt_priority(rt_priority, "estimator " + cfg.drone);  // before any DDS thread exists
    mesh::Participant participant(cfg, "estimator");
    spdlog::info("estimator[{}]: up ({}), states on {}, camera {}x{} fx={:.3f} px, velocity gain {:.3f} /s", cfg.drone,
                 setup.source, to_string(on), params.estimator.core.camera.width_px,
                 params.estimator.core.camera.height_px, params.estimator.core.camera.fx_px,
                 params.estimator.core.velocity_gain_per_s);
    const auto loop = orcamesh::estimator_service::run_estimator(est, participant, cfg.drone, stop);
    orcamesh::estimator_service::print_tracks(est);
    node::CountersLine line{"estimator", cfg.drone, {}};
    node::add_fields(line, est.counters());
    loop.add_to(line, est.estimator().snapshot().tracks.size());
    std::printf("%s\n", node::format_counters_line(line).c_str());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("orcamesh_estimator: {}", e.what());
    return 1;
  }
}
