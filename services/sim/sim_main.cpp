// orcamesh_sim: the physical world of the mesh. A shell: options, participant, sim::MeshWorld
// (endpoints, physics and sensor threads: orcamesh/sim/mesh_world.hpp, on world::World and
// world::Pacer), run, report (world::SimReport, sim_run.hpp).
//
// Each drone gets only what its own sensors would give (images, camera_info, odometry); the
// world's truth goes to rt/world/mocap; commands come from rt/<drone>/cmd_velocity (or its
// preferred_velocity for a non-cooperative drone). A drone whose commands miss their deadline
// (--cmd-deadline, default the scenario's dynamics.command_timeout_s) hovers at once.
// --scenario is a plain scenario file; trial K of an experiment is flown from the file
// `orcamesh_experiments EXPERIMENT --write-trial K --out FILE` writes.
// stderr: spdlog; stdout: the `collision ...` lines and the final `sim_time_s=...` line.
#include <sys/resource.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/sim/mesh_world.hpp"
#include "orcamesh/sim/start_gate.hpp"
#include "orcamesh/vision/frame_memory.hpp"

namespace mesh = orcamesh::mesh;
namespace world = orcamesh::world;

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("sim"));  // stdout: the result lines only
  CLI::App app{
      "orcamesh_sim: the simulated physical world (quadrotors, cameras with AprilTags, odometry, motion capture)\n"
      "Per drone <d> of the scenario it writes rt/<d>/camera/image (30 Hz, sensor), rt/<d>/camera/camera_info "
      "(status: latched, with the first frame and then once a second), rt/<d>/odometry (60 Hz, sensor) and reads rt/<d>/cmd_velocity (control, deadline => hover); "
      "it writes rt/world/mocap (100 Hz, control). A drone with 'cooperative: false' in the scenario is flown "
      "directly by its pilot: for it rt/<d>/preferred_velocity is read instead of cmd_velocity. The participant is "
      "always in namespace 'world'."};
  std::string scenario_path;
  orcamesh::sim::MeshWorldOptions opt;
  opt.duration_s = opt.cmd_deadline_s = -1.0;  // the scenario's
  int nice_value = 0;
  app.add_option("--scenario", scenario_path,
                 "scenario YAML file (see deploy/scenarios/; trial K of an experiment: orcamesh_experiments EXP "
                 "--write-trial K --out FILE)")
      ->required();
  app.add_option("--rate-factor", opt.rate_factor, "simulated seconds per wall second (1 = real time)")
      ->check(CLI::Range(0.01, 100.0));
  app.add_option("--duration", opt.duration_s, "stop after this simulated time, s (default: the scenario's; 0: run until "
                                               "SIGINT/SIGTERM)");
  app.add_option("--cmd-deadline", opt.cmd_deadline_s, "cmd_velocity deadline, s (>= 0.1; default: the scenario's "
                                                       "dynamics.command_timeout_s)");
  app.add_option("--nice", nice_value,
                 "scheduling priority of the whole simulator, -20..19 (default 0). The simulator stands in for "
                 "physics and sensors, which never wait for a CPU: world.yaml gives it -5 so that on a busy machine "
                 "the services under test, not the world, are the ones that wait. Needs CAP_SYS_NICE or an RLIMIT_NICE "
                 "that allows it (containers: ulimits nice 25 for -5) for < 0; without it the simulator says so and "
                 "runs at 0")
      ->check(CLI::Range(-20, 19));
  app.add_option("--rt-priority", opt.rt_priority,
                 "real-time priority (SCHED_FIFO, 1..98) of the physics thread and, one below it (at least 1), the "
                 "sensor thread (every DDS write of the world's sensors); 0 (default) leaves them time-shared. They sleep between ticks and use a few percent of "
                 "a core, so the world keeps its clock however busy the services under test are (ignored above rate "
                 "factor 1, where the world is busy by design). Fast DDS's own threads (the vehicles' command intake, "
                 "every cmd_velocity sample) run at 10 below it (at least 1): ahead of every time-shared process, "
                 "with the drones' control path (priority 10 in the compose files), so actuation never waits behind "
                 "observers or pilots. Needs CAP_SYS_NICE or an RLIMIT_RTPRIO "
                 "at least this high (containers: ulimits rtprio); without it the simulator says so and runs "
                 "time-shared")
      ->check(CLI::Range(0, 98));
  std::string start_gate;
  double start_gate_timeout_s = 30.0;
  app.add_option("--start-gate", start_gate,
                 "hold the world's clock at zero until these have joined: drones (each cooperative drone's detector, "
                 "estimator, avoidance), pilots, logger, comma-separated; default none (start at once). See "
                 "orcamesh/sim/start_gate.hpp");
  app.add_option("--start-gate-timeout", start_gate_timeout_s, "start anyway after this long, saying what is missing, s")
      ->check(CLI::Range(0.0, 3600.0));
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  CLI11_PARSE(app, argc, argv);
  orcamesh::vision::keep_frame_memory();  // frame loops reuse their buffers (frame_memory.hpp)
  if (opt.rt_priority > 0 && opt.rate_factor > 1.0) {
    // Faster than real time the world is busy by design: at real-time priority it would take a
    // core from the services it is testing.
    spdlog::warn("orcamesh_sim: --rt-priority ignored at --rate-factor {:.2f} > 1: time-shared", opt.rate_factor);
    opt.rt_priority = 0;
  }
  // Before any thread exists (DDS threads inherit it; on Linux the nice value is per thread).
  if (nice_value != 0 && ::setpriority(PRIO_PROCESS, 0, nice_value) != 0) {
    spdlog::warn("orcamesh_sim: --nice {} not applied ({}): running at the default priority", nice_value,
                 std::strerror(errno));
  }

  try {
    auto& stop = mesh::ShutdownSignal::install();
    const orcamesh::sim::StartGateNeeds gate = orcamesh::sim::parse_start_gate_needs(start_gate);
    world::World w(world::load_scenario_file(scenario_path));
    const world::Scenario& sc = w.scenario();
    if (opt.duration_s < 0.0) opt.duration_s = sc.duration_s;
    if (opt.cmd_deadline_s < 0.0) opt.cmd_deadline_s = std::max(0.1, sc.dynamics.command_timeout_s);
    mesh::MeshConfig cfg = mesh_options.resolve();
    cfg.drone = std::string(mesh::topics::world);
    // The command intake: Fast DDS's threads, created with the participant, inherit this
    // thread's policy; the physics and sensor threads go higher in MeshWorld::run.
    if (opt.rt_priority > 0) {
      mesh::apply_rt_priority(std::max(1, opt.rt_priority - 10), "sim (DDS threads: command intake)");
    }
    mesh::Participant participant(cfg, "sim");
    orcamesh::sim::MeshWorld sim(w, participant, opt);
    spdlog::info("orcamesh_sim: {} drones from {} (seed {}), rate factor {:.2f}, {}", w.size(), scenario_path, sc.seed,
                 opt.rate_factor, opt.duration_s > 0.0 ? "duration " + std::to_string(opt.duration_s) + " s" : "until stopped");
    orcamesh::sim::wait_for_start(participant, sc, gate, start_gate_timeout_s, stop);
    const world::SimReport r = sim.run(stop);  // from its end on, a stalled teardown exits with code 3
    for (const world::CollisionEvent& e : w.collisions())
      std::printf("%s\n", world::format_collision_line(e, w.name(e.a), w.name(e.b)).c_str());
    std::printf("%s\n", world::format_sim_line(r).c_str());
    std::fflush(stdout);  // the result is on record even if DDS teardown were to stall
  } catch (const std::exception& e) {
    spdlog::error("orcamesh_sim: {}", e.what());
    return 1;
  }
  return 0;
}
