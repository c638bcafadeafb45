// orcamesh_detector: one drone's AprilTag detector on the mesh. A shell: options, participant,
// node::DetectorNode (which images to detect, when to forget tracked tags), run, report.
//
//   reads  rt/<drone>/camera/image        sensor_msgs/Image        sensor QoS (latest only)
//          rt/<drone>/camera/camera_info  sensor_msgs/CameraInfo   status QoS (checked, never applied)
//     or   a camera device / video file through OpenCV VideoCapture (--source)
//   writes rt/<drone>/detections          orcamesh_msgs/Detections control QoS, one per detected
//                                         image, also when no tag was seen; each detection names
//                                         the drone its tag belongs to
// The callback keeps only the newest image (a frame that arrives while one is detected replaces
// the unread one: counted as images_overwritten); the worker decodes (wire::decode_grey) and
// hands it to the node. Images the validator refuses (layout, sizes beyond 4096 px or 64 MiB)
// or stamped beyond the node's bounds, and camera_info stamped ahead, are refused at reception
// (mesh::stamp_guard), so they never displace a genuine image: rejected_samples counts them. Intrinsics: the scenario's camera, as the simulator renders and the
// estimator and the runner assume; a camera_info that differs is counted and logged once per
// camera, never applied. Final line: node::CountersLine (counters.hpp).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "orcamesh/drone/drone_setup.hpp"
#include "orcamesh/drone/node_params.hpp"
#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/node/counters.hpp"
#include "orcamesh/vision/frame_source.hpp"
#include "orcamesh/wire/wire.hpp"

namespace mesh = orcamesh::mesh;
namespace node = orcamesh::node;
namespace vision = orcamesh::vision;
namespace wire = orcamesh::wire;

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
  try {
    spdlog::set_default_logger(spdlog::stderr_color_mt("detector"));  // stdout: the counters line only
    auto& stop = mesh::ShutdownSignal::install();
    const mesh::MeshConfig cfg = mesh_options.resolve();
    if (const auto& file = mesh_options.config_file()) file->reject_unknown_keys();  // mesh: only
    const orcamesh::drone::DroneSetup setup = setup_options.load(cfg.drone);
    const auto params = orcamesh::drone::make_node_params(setup.params, setup.pipeline.states_on,
                                                          setup.scenario.camera.rate_hz);
    node::DetectorNode det(params.detector);
    const vision::CameraModel& camera = params.detector.core.camera;
    std::optional<vision::VideoFrameSource> video;
    if (source.rfind("device:", 0) == 0) {
      video = vision::VideoFrameSource::open_device(std::stoi(source.substr(7)), [] { return mesh::wall_now_s(); },
                                                    camera.width_px, camera.height_px);
    } else if (source.rfind("file:", 0) == 0) {
      video = vision::VideoFrameSource::open_file(source.substr(5), mesh::wall_now_s());
    } else if (source != "dds") {
      throw std::invalid_argument("--source: expected dds, device:N or file:PATH, got '" + source + "'");
    }
    mesh::apply_rt_priority(rt_priority, "detector " + cfg.drone);  // before any DDS thread exists
    mesh::Participant participant(cfg, "detector");
    auto writer = participant.make_writer<orcamesh_msgs::msg::DetectionsPubSubType>(mesh::topics::detections,
                                                                                   mesh::QosKind::control);
    mesh::Latest<sensor_msgs::msg::Image> image_slot;
    mesh::Latest<sensor_msgs::msg::CameraInfo> info_slot;
    mesh::Reader<sensor_msgs::msg::ImagePubSubType> image_r;
    mesh::Reader<sensor_msgs::msg::CameraInfoPubSubType> info_r;
    if (!video) {
      mesh::ReaderHandlers<sensor_msgs::msg::Image> hi;
      hi.on_sample = [&](const sensor_msgs::msg::Image& m, const mesh::SampleMeta&) { image_slot.put(m); };
      // The node's stamp bounds, at reception too: an image stamped ahead or too old never
      // displaces a genuine one from the latest-only slot (the node judges again at the take).
      hi.validate = mesh::stamp_guard<sensor_msgs::msg::Image>(params.detector.timing.max_stamp_ahead_s,
                                                               params.detector.max_image_age_s);
      image_r = participant.make_reader<sensor_msgs::msg::ImagePubSubType>(mesh::topics::camera_image, mesh::QosKind::sensor, std::move(hi));
      mesh::ReaderHandlers<sensor_msgs::msg::CameraInfo> hc;
      hc.on_sample = [&](const sensor_msgs::msg::CameraInfo& m, const mesh::SampleMeta&) { info_slot.put(m); };
      // Latched (a late joiner gets an old one): only stamps ahead are refused.
      hc.validate = mesh::stamp_guard<sensor_msgs::msg::CameraInfo>(params.detector.timing.max_stamp_ahead_s);
      info_r = participant.make_reader<sensor_msgs::msg::CameraInfoPubSubType>(mesh::topics::camera_info, mesh::QosKind::status, std::move(hc));
    }
    spdlog::info("detector[{}]: up ({}), source {}, {}, decimate {}, full-frame period {}, camera {}x{} fx={:.3f} px",
                 cfg.drone, setup.source, source, params.detector.core.family, params.detector.core.decimate,
                 params.detector.core.full_frame_period, camera.width_px, camera.height_px, camera.fx_px);

    const wire::DetectionSource src{cfg.drone, params.detector.core.family, camera.width_px, camera.height_px};
    std::uint64_t refused = 0, written = 0, write_failures = 0;
    std::vector<double> detect_ms;
    cv::Mat storage;
    auto detect = [&](const cv::Mat& grey, double stamp_s) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::optional<vision::DetectionFrame> f = det.on_image(grey, stamp_s, mesh::wall_now_s());
      if (!f) return;
      if (detect_ms.size() < 100000) detect_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      (writer.write(wire::encode_detections(*f, src)) ? written : write_failures) += 1;
    };
    const auto start = std::chrono::steady_clock::now();
    while (!stop.requested() && (duration_s <= 0.0 || std::chrono::steady_clock::now() - start < std::chrono::duration<double>(duration_s))) {
      if (video) {
        vision::GreyFrame frame;
        if (!video->read(frame)) break;
        if (source.rfind("file:", 0) == 0) {  // play at the file's own rate
          const double wait_s = frame.stamp_s - mesh::wall_now_s();
          if (wait_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(std::min(wait_s, 1.0)));
        }
        detect(frame.image, frame.stamp_s);
        continue;
      }
      if (auto info = info_slot.try_take()) {
        const auto cam = wire::decode_camera_info(*info);
        if (det.on_camera_info(cam ? std::optional<vision::CameraModel>(*cam) : std::nullopt) ==
            node::CameraInfoCheck::kNewMismatch) {
          spdlog::warn("detector[{}]: camera_info {}x{} fx={} fy={} cx={} cy={} px{} differs from the scenario's camera; "
                       "keeping the scenario's (fix the scenario's camera: section)", cfg.drone, info->width(),
                       info->height(), info->k()[0], info->k()[4], info->k()[2], info->k()[5], cam ? "" : " (invalid)");
        }
      }
      std::optional<sensor_msgs::msg::Image> img = image_slot.wait_take(std::chrono::milliseconds(100));
      if (!img) continue;
      const auto grey = wire::decode_grey(*img, storage);
      const auto stamp = wire::decode_stamp(img->header().stamp());
      if (!grey || !stamp) {
        ++refused;
        continue;
      }
      detect(*grey, *stamp);
    }
    image_slot.close();
    info_slot.close();
    std::sort(detect_ms.begin(), detect_ms.end());
    node::CountersLine line{"detector", cfg.drone, {}};
    node::add_fields(line, det.counters());
    line.add("images_overwritten", static_cast<double>(image_slot.overwritten()));
    line.add("refused_decode", static_cast<double>(refused)).add("written", static_cast<double>(written));
    line.add("write_failures", static_cast<double>(write_failures));
    line.add("rejected_samples", static_cast<double>(mesh::rejected_samples(participant.stats())));
    line.add("median_detect_ms", detect_ms.empty() ? -1.0 : detect_ms[detect_ms.size() / 2]);
    std::printf("%s\n", node::format_counters_line(line).c_str());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("orcamesh_detector: {}", e.what());
    return 1;
  }
}
