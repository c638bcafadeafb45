// orcamesh_detector: one drone's AprilTag detector on the mesh. A shell: options, participant,
// node::DetectorNode (which images to detect, when to forget tracked tags), run
// (src/detector_loop.hpp: the source, the endpoints and the worker), report.
//
//   reads  rt/<drone>/camera/image and camera_info (and camera/<name>/image, camera_info of every
//          further camera of the scenario's rig), or a camera device / video file (--source)
//   writes rt/<drone>/detections, one per detected image; each detection names its tag's drone
// Final line: node::CountersLine (counters.hpp).
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "orcamesh/drone/drone_setup.hpp"
#include "orcamesh/drone/node_params.hpp"
#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/node/counters.hpp"
#include "orcamesh/vision/frame_memory.hpp"
#include "src/detector_loop.hpp"

namespace mesh = orcamesh::mesh;
namespace node = orcamesh::node;

int main(int argc, char** argv) {
  CLI::App app{"orcamesh_detector: AprilTag detector of one drone (core vision::TagDetector, node node::DetectorNode).\n"
               "Reads rt/<drone>/camera/image (mono8/mono16/bgr8/rgb8/bgra8/rgba8) and camera_info, or --source;\n"
               "writes rt/<drone>/detections per detected image. Parameters from --scenario (as the runner)."};
  std::string source = "dds";
  double duration_s = 0.0;
  app.add_option("--source", source, "dds (default), device:N (VideoCapture camera N) or file:PATH (a video, at its rate)");
  app.add_option("--duration", duration_s, "stop after this many seconds (0: until SIGINT/SIGTERM)")->check(CLI::Range(0.0, 1e6));
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  int rt_priority = 0;
  mesh::add_rt_priority_option(app, rt_priority);
  orcamesh::drone::DroneSetupOptions setup_options;
  setup_options.add_to(app);
  CLI11_PARSE(app, argc, argv);
  orcamesh::vision::keep_frame_memory();  // frame loops reuse their buffers (frame_memory.hpp)
  try {
    spdlog::set_default_logger(spdlog::stderr_color_mt("detector"));  // stdout: the counters line only
    auto& stop = mesh::ShutdownSignal::install();
    const mesh::MeshConfig cfg = mesh_options.resolve();
    if (const auto& file = mesh_options.config_file()) file->reject_unknown_keys();  // mesh: only
    const orcamesh::drone::DroneSetup setup = setup_options.load(cfg.drone);
    const auto params = orcamesh::drone::make_node_params(setup.params, setup.pipeline.states_on,
                                                          orcamesh::world::first_camera_rate_hz(setup.scenario));
    std::vector<node::DetectorNode> dets;  // one per camera of the drone's rig
    for (const node::DetectorNodeParams& p : params.detectors()) dets.emplace_back(p);
    const std::vector<orcamesh::world::RigCamera> rig = orcamesh::world::rig_of(setup.scenario);
    const auto& camera = params.detector.core.camera;
    mesh::apply_rt_priority(rt_priority, "detector " + cfg.drone);  // before any DDS thread exists
    mesh::Participant participant(cfg, "detector");
    orcamesh::detector_service::Source images = orcamesh::detector_service::open_source(source, camera);
    spdlog::info("detector[{}]: up ({}), source {}, {}, decimate {}, full-frame period {}, camera {}x{} fx={:.3f} px, "
                 "{} camera(s) in the rig",
                 cfg.drone, setup.source, source, params.detector.core.family, params.detector.core.decimate,
                 params.detector.core.full_frame_period, camera.width_px, camera.height_px, camera.fx_px, rig.size());
    const auto loop =
        orcamesh::detector_service::run_detector(dets, rig, images, participant, cfg.drone, duration_s, stop);
    node::CountersLine line{"detector", cfg.drone, {}};
    node::add_fields(line, orcamesh::detector_service::total_counters(dets));
    loop.add_to(line);
    std::printf("%s\n", node::format_counters_line(line).c_str());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("orcamesh_detector: {}", e.what());
    return 1;
  }
}
