// orcamesh_detector: one drone's AprilTag detector, a thin shell over orcamesh::vision, with
// its core parameters from the same plain scenario file (and its pipeline: section) as the
// in-process trial runner (drone::load_drone_setup(--scenario, drone).params.detector: family, decimate,
// quad_sigma, min_decision_margin, camera intrinsics, tag id -> drone and tag sizes of every
// drone of the scenario). --config only carries the `mesh:` section.
//
//   reads  rt/<drone>/camera/image        sensor_msgs/Image        sensor QoS (latest only)
//          rt/<drone>/camera/camera_info  sensor_msgs/CameraInfo   status QoS (intrinsics)
//     or   a camera device / video file through OpenCV VideoCapture (--source)
//   writes rt/<drone>/detections          orcamesh_msgs/Detections control QoS, one per frame
//                                         processed, also when no tag was seen
//
// Threads: DDS callbacks only put the newest image / camera info into a Latest slot; one
// worker thread (main) converts, calls TagDetector::detect() and publishes. A frame that
// arrives while the previous one is being processed replaces the unread one (counted as
// skipped): the detector always works on the newest image.
//
// Intrinsics: the scenario's camera wins (width_px, height_px, hfov_deg -> square pixels,
// principal point at the centre, as the simulator renders and the trial runner assumes). The
// estimator uses the same scenario intrinsics for its pixel model and never sees camera_info,
// so taking camera_info's numbers here would split detector and estimator. camera_info is only
// checked: a sample whose size or K (fx, fy, cx, cy; within 1e-3 px) differs from the
// scenario's is counted (camera_info_mismatches) and logged once per distinct camera; frames
// are still processed with the scenario's intrinsics (an image of another size is counted as
// bad). For a real camera (--source device:N|file:PATH, or DDS from a camera driver), put its
// resolution and horizontal field of view into the scenario's camera: section; the device is
// opened at the scenario's width x height. Distortion is ignored (rectified images assumed).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgproc.hpp>

#include "orcamesh/config/config.hpp"
#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/drone/drone_setup.hpp"
#include "orcamesh/vision/frame_source.hpp"
#include "orcamesh/vision/tag_detector.hpp"

namespace mesh = orcamesh::mesh;
namespace vision = orcamesh::vision;

namespace {

using ImageT = sensor_msgs::msg::ImagePubSubType;
using InfoT = sensor_msgs::msg::CameraInfoPubSubType;
using DetT = orcamesh_msgs::msg::DetectionsPubSubType;

constexpr const char* kHelp =
    "orcamesh_detector: AprilTag detector of one drone (core: orcamesh::vision::TagDetector).\n"
    "Topics (drone = --drone or mesh.drone of --config):\n"
    "  reads  rt/<drone>/camera/image (sensor_msgs/Image, mono8/bgr8/rgb8/bgra8/rgba8/mono16; sensor QoS)\n"
    "         rt/<drone>/camera/camera_info (sensor_msgs/CameraInfo; status QoS), unless --source is a\n"
    "         device or a file\n"
    "  writes rt/<drone>/detections (orcamesh_msgs/Detections; control QoS), one per processed frame,\n"
    "         also when empty; header.stamp = the image's stamp\n"
    "Parameters (--scenario FILE, required): the plain scenario file the simulator reads, with its\n"
    "  pipeline: section (trial K of an experiment: orcamesh_experiments EXP --write-trial K --out FILE);\n"
    "  the core's parameters are exactly the in-process runner's\n"
    "  (drone::load_drone_setup -> make_pipeline_params: the pipeline section's detector_decimate,\n"
    "  detector_full_frame_period (windowed search between full-frame ones; 1 = whole image always),\n"
    "  detector_quad_sigma, detector_min_margin; the scenario's camera and every drone's tags and tag size).\n"
    "  --config FILE carries only the mesh: section (any other key is refused).\n"
    "Intrinsics: the scenario's camera wins; camera_info is compared with it (mismatches counted and\n"
    "  logged, never applied), so detector, estimator and runner use one camera model.\n"
    "Distance model: d = Z * |ray(centre)| with Z = tag_size / edge (normalised units), see\n"
    "  tag_detector.hpp.\n"
    "Exit: SIGINT/SIGTERM stop it cleanly and print its counters.";

struct Counters {
  std::uint64_t frames_in = 0, frames_published = 0, publish_failures = 0, bad_images = 0;
  std::uint64_t detections = 0, camera_info_seen = 0, camera_info_mismatches = 0;
  std::uint64_t full_frame_searches = 0, window_searches = 0;  // detector core's SearchMode
  std::vector<double> detect_ms, frame_ms;  // core only; whole frame in this process (take -> written)
};

double median_of(std::vector<double> v) {
  if (v.empty()) return -1.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The grey view of an Image message: wraps mono8 data without copying, converts the others.
bool grey_of(const sensor_msgs::msg::Image& img, cv::Mat& storage, cv::Mat& grey) {
  const int w = static_cast<int>(img.width()), h = static_cast<int>(img.height());
  auto* data = const_cast<uint8_t*>(img.data().data());
  const std::size_t step = img.step();
  const std::string& enc = img.encoding();
  if (enc == "mono8") {
    grey = cv::Mat(h, w, CV_8UC1, data, step);
    return true;
  }
  if (enc == "mono16") {
    cv::Mat(h, w, CV_16UC1, data, step).convertTo(storage, CV_8U, 1.0 / 256.0);
  } else if (enc == "bgr8") {
    cv::cvtColor(cv::Mat(h, w, CV_8UC3, data, step), storage, cv::COLOR_BGR2GRAY);
  } else if (enc == "rgb8") {
    cv::cvtColor(cv::Mat(h, w, CV_8UC3, data, step), storage, cv::COLOR_RGB2GRAY);
  } else if (enc == "bgra8") {
    cv::cvtColor(cv::Mat(h, w, CV_8UC4, data, step), storage, cv::COLOR_BGRA2GRAY);
  } else if (enc == "rgba8") {
    cv::cvtColor(cv::Mat(h, w, CV_8UC4, data, step), storage, cv::COLOR_RGBA2GRAY);
  } else {
    return false;
  }
  grey = storage;
  return true;
}

std::optional<vision::CameraModel> camera_of(const sensor_msgs::msg::CameraInfo& info) {
  vision::CameraModel c;
  c.width_px = static_cast<int>(info.width());
  c.height_px = static_cast<int>(info.height());
  c.fx_px = info.k()[0];
  c.fy_px = info.k()[4];
  c.cx_px = info.k()[2];
  c.cy_px = info.k()[5];
  try {
    c.validate();
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
  return c;
}

// Same size and K within 1e-3 px (the simulator sends the scenario's numbers as doubles).
bool same(const vision::CameraModel& a, const vision::CameraModel& b) {
  constexpr double tol_px = 1e-3;
  return a.width_px == b.width_px && a.height_px == b.height_px && std::abs(a.fx_px - b.fx_px) <= tol_px &&
         std::abs(a.fy_px - b.fy_px) <= tol_px && std::abs(a.cx_px - b.cx_px) <= tol_px &&
         std::abs(a.cy_px - b.cy_px) <= tol_px;
}

orcamesh_msgs::msg::Detections to_message(const vision::DetectionFrame& f, const std::string& drone,
                                          const std::string& family, const vision::CameraModel& cam,
                                          const builtin_interfaces::msg::Time& stamp) {
  orcamesh_msgs::msg::Detections m;
  m.header().stamp(stamp);
  m.header().frame_id(drone + "/camera_optical");
  m.drone(drone);
  m.image_width_px(static_cast<uint32_t>(cam.width_px));
  m.image_height_px(static_cast<uint32_t>(cam.height_px));
  m.detections().reserve(f.detections.size());
  for (const auto& d : f.detections) {
    orcamesh_msgs::msg::TagDetection t;
    t.tag_id(d.tag_id);
    t.family(family);
    t.center().x_px(d.centre_px.x());
    t.center().y_px(d.centre_px.y());
    for (int k = 0; k < 4; ++k) {
      t.corners()[k].x_px(d.corners_px[k].x());
      t.corners()[k].y_px(d.corners_px[k].y());
    }
    t.decision_margin(d.decision_margin);
    t.hamming(d.hamming);
    t.distance_m(d.distance_m);
    m.detections().push_back(std::move(t));
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kHelp};
  std::string source = "dds";
  double duration_s = 0.0;
  app.add_option("--source", source,
                 "dds (default: rt/<drone>/camera/image), device:N (camera N through VideoCapture) or file:PATH "
                 "(a video file, played at its own frame rate)");
  app.add_option("--duration", duration_s, "stop after this many seconds of wall time (0: until SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 1e6));
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  int rt_priority = 0;
  mesh::add_rt_priority_option(app, rt_priority);
  orcamesh::drone::DroneSetupOptions setup_options;
  setup_options.add_to(app);
  CLI11_PARSE(app, argc, argv);

  try {
    auto& stop = mesh::ShutdownSignal::install();
    const mesh::MeshConfig cfg = mesh_options.resolve();
    const std::string drone = cfg.drone;
    if (const auto& file = mesh_options.config_file()) file->reject_unknown_keys();  // mesh: only
    const orcamesh::drone::DroneSetup setup = setup_options.load(drone);
    const vision::TagDetectorParams& params = setup.params.detector;
    vision::TagDetector detector(params);

    mesh::apply_rt_priority(rt_priority, std::string("detector ") + cfg.drone);  // before any DDS thread exists
    mesh::Participant participant(cfg, "detector");
    auto writer = participant.make_writer<DetT>(mesh::topics::detections, mesh::QosKind::control);

    mesh::Latest<sensor_msgs::msg::Image> image_slot;
    mesh::Latest<sensor_msgs::msg::CameraInfo> info_slot;
    mesh::Reader<ImageT> image_reader;
    mesh::Reader<InfoT> info_reader;
    std::optional<vision::VideoFrameSource> video;
    if (source == "dds") {
      mesh::ReaderHandlers<sensor_msgs::msg::Image> hi;
      hi.on_sample = [&](const sensor_msgs::msg::Image& m, const mesh::SampleMeta&) { image_slot.put(m); };
      image_reader = participant.make_reader<ImageT>(mesh::topics::camera_image, mesh::QosKind::sensor, std::move(hi));
      mesh::ReaderHandlers<sensor_msgs::msg::CameraInfo> hc;
      hc.on_sample = [&](const sensor_msgs::msg::CameraInfo& m, const mesh::SampleMeta&) { info_slot.put(m); };
      info_reader = participant.make_reader<InfoT>(mesh::topics::camera_info, mesh::QosKind::status, std::move(hc));
    } else if (source.rfind("device:", 0) == 0) {
      video = vision::VideoFrameSource::open_device(std::stoi(source.substr(7)), [] { return mesh::wall_now_s(); },
                                                    params.camera.width_px, params.camera.height_px);
    } else if (source.rfind("file:", 0) == 0) {
      video = vision::VideoFrameSource::open_file(source.substr(5), mesh::wall_now_s());
    } else {
      throw std::invalid_argument("--source: expected dds, device:N or file:PATH, got '" + source + "'");
    }

    std::fprintf(stderr,
                 "detector %s: %s (seed %llu), source %s, family %s, decimate %.1f, min margin %.1f, full-frame "
                 "period %d, %zu mapped tags, camera %dx%d fx=%.3f fy=%.3f cx=%.3f cy=%.3f px\n",
                 drone.c_str(), setup.source.c_str(), static_cast<unsigned long long>(setup.scenario.seed), source.c_str(), params.family.c_str(),
                 params.decimate, params.min_decision_margin, params.full_frame_period, params.tag_to_drone.size(), params.camera.width_px,
                 params.camera.height_px, params.camera.fx_px, params.camera.fy_px, params.camera.cx_px,
                 params.camera.cy_px);
    std::vector<vision::CameraModel> reported;  // mismatching cameras already logged
    Counters n;
    const auto start = std::chrono::steady_clock::now();
    cv::Mat storage, grey;
    auto process = [&](const cv::Mat& image, double stamp_s, const builtin_interfaces::msg::Time& stamp,
                       std::chrono::steady_clock::time_point taken) {
      ++n.frames_in;
      const auto t0 = std::chrono::steady_clock::now();
      const vision::DetectionFrame f = detector.detect(image, stamp_s);
      if (n.detect_ms.size() < 100000) n.detect_ms.push_back(ms_since(t0));
      if (f.status != vision::FrameStatus::kOk) {
        ++n.bad_images;
        return;
      }
      n.detections += f.detections.size();
      if (f.search == vision::SearchMode::kWindows) ++n.window_searches;
      else ++n.full_frame_searches;
      if (writer.write(to_message(f, drone, params.family, detector.params().camera, stamp))) ++n.frames_published;
      else ++n.publish_failures;
      if (n.frame_ms.size() < 100000) n.frame_ms.push_back(ms_since(taken));
    };

    while (!stop.requested()) {
      if (duration_s > 0.0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= duration_s) {
        break;
      }
      if (video) {
        vision::GreyFrame frame;
        if (!video->read(frame)) break;
        if (source.rfind("file:", 0) == 0) {  // play at the file's own rate
          const double wait_s = frame.stamp_s - mesh::wall_now_s();
          if (wait_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(std::min(wait_s, 1.0)));
        }
        process(frame.image, frame.stamp_s, mesh::from_seconds(frame.stamp_s), std::chrono::steady_clock::now());
        continue;
      }
      if (auto info = info_slot.try_take()) {
        ++n.camera_info_seen;
        const std::optional<vision::CameraModel> cam = camera_of(*info);
        if (!cam || !same(*cam, params.camera)) {
          ++n.camera_info_mismatches;
          const vision::CameraModel shown = cam.value_or(vision::CameraModel{});
          if (std::none_of(reported.begin(), reported.end(), [&](const auto& r) { return same(r, shown); })) {
            reported.push_back(shown);
            std::fprintf(stderr,
                         "detector %s: camera_info %ux%u fx=%.3f fy=%.3f cx=%.3f cy=%.3f px%s differs from the "
                         "scenario's camera; keeping the scenario's (fix the scenario's camera: section)\n",
                         drone.c_str(), info->width(), info->height(), info->k()[0], info->k()[4], info->k()[2],
                         info->k()[5], cam ? "" : " (invalid)");
          }
        }
      }
      std::optional<sensor_msgs::msg::Image> img = image_slot.wait_take(std::chrono::milliseconds(100));
      if (!img) continue;
      const auto taken = std::chrono::steady_clock::now();
      if (!grey_of(*img, storage, grey)) {
        ++n.bad_images;
        continue;
      }
      process(grey, mesh::to_seconds(img->header().stamp()), img->header().stamp(), taken);
    }
    image_slot.close();
    info_slot.close();
    std::printf("detector %s: frames_in=%llu published=%llu detections=%llu bad_images=%llu "
                "publish_failures=%llu skipped_frames=%zu camera_info_seen=%llu camera_info_mismatches=%llu "
                "median_detect_ms=%.3f median_frame_ms=%.3f full_frame_searches=%llu window_searches=%llu\n",
                drone.c_str(), static_cast<unsigned long long>(n.frames_in),
                static_cast<unsigned long long>(n.frames_published), static_cast<unsigned long long>(n.detections),
                static_cast<unsigned long long>(n.bad_images), static_cast<unsigned long long>(n.publish_failures),
                image_slot.overwritten(), static_cast<unsigned long long>(n.camera_info_seen),
                static_cast<unsigned long long>(n.camera_info_mismatches), median_of(n.detect_ms),
                median_of(n.frame_ms), static_cast<unsigned long long>(n.full_frame_searches),
                static_cast<unsigned long long>(n.window_searches));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orcamesh_detector: %s\n", e.what());
    return 1;
  }
}
