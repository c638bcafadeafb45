// orcamesh_avoidance: one drone's 3-D ORCA avoidance on the mesh. A shell: options,
// participant, node::AvoidanceNode (every decision about time), run (src/avoidance_loop.hpp:
// the endpoints and the worker), report.
//
//   reads  rt/<drone>/odometry, preferred_velocity, relative_states
//   writes rt/<drone>/cmd_velocity, avoidance/status
// Only this drone's own topics: a drone knows of others only through its camera.
// When it decides and what a lost input does: node/avoidance_node.hpp, node/timing.hpp.
// Final line: node::CountersLine (counters.hpp).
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
#include "src/avoidance_loop.hpp"

namespace mesh = orcamesh::mesh;
namespace node = orcamesh::node;

int main(int argc, char** argv) {
  CLI::App app{"orcamesh_avoidance: 3-D ORCA on one drone (core orcamesh::avoidance, node node::AvoidanceNode).\n"
               "Reads rt/<drone>/odometry, preferred_velocity, relative_states; writes rt/<drone>/cmd_velocity and\n"
               "avoidance/status. Parameters from --scenario (as the in-process runner), timing from node/timing.hpp."};
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  int rt_priority = 0;
  mesh::add_rt_priority_option(app, rt_priority);
  orcamesh::drone::DroneSetupOptions setup_options;
  setup_options.add_to(app);
  CLI11_PARSE(app, argc, argv);
  try {
    spdlog::set_default_logger(spdlog::stderr_color_mt("avoidance"));  // stdout: the counters line only
    auto& stop = mesh::ShutdownSignal::install();
    const mesh::MeshConfig cfg = mesh_options.resolve();
    if (const auto& file = mesh_options.config_file()) file->reject_unknown_keys();  // mesh: only
    const orcamesh::drone::DroneSetup setup = setup_options.load(cfg.drone);
    const auto params = orcamesh::drone::make_node_params(setup.params, setup.pipeline.states_on,
                                                          orcamesh::world::first_camera_rate_hz(setup.scenario));
    node::AvoidanceNode avoid(params.avoidance);
    mesh::apply_rt_priority(rt_priority, "avoidance " + cfg.drone);  // before any DDS thread exists
    mesh::Participant participant(cfg, "avoidance");
    spdlog::info("avoidance[{}]: up ({}), ellipsoid r={} m h={} m, tau={} s, vmax={} m/s", cfg.drone, setup.source,
                 setup.params.avoidance.shape.radius_xy_m, setup.params.avoidance.shape.half_height_m,
                 setup.params.avoidance.time_horizon_s, setup.params.avoidance.max_speed_mps);
    const auto loop = orcamesh::avoidance_service::run_avoidance(avoid, participant, cfg.drone, stop);
    node::CountersLine line{"avoidance", cfg.drone, {}};
    node::add_fields(line, avoid.counters());
    loop.add_to(line);
    std::printf("%s\n", node::format_counters_line(line).c_str());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("orcamesh_avoidance: {}", e.what());
    return 1;
  }
}
