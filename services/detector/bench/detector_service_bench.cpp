// Per-frame time of the detector THROUGH THE SERVICE PATH, against the AprilTag library's own
// detection time on the same frames. Run by run_service_bench.sh next to orcamesh_sim and
// orcamesh_detector (separate processes, real DDS on loopback).
//
// This peer reads rt/<drone>/camera/image and rt/<drone>/detections. For every frame it
// matches the two by stamp and records, on its own wall clock,
//   service_ms = reception of the Detections - reception of the Image
// i.e. DDS delivery of the image to the detector + conversion + detect() + publish + delivery
// of the Detections (the peer's own image delivery is about the detector's). After the run it
// runs the bare apriltag_detector_detect() (tag36h11, decimate 1, 1 thread, as the detector's
// defaults) on the same images and prints both medians and 99th percentiles.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/vision/frame_memory.hpp"

namespace mesh = orcamesh::mesh;

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"detector_service_bench: service-path per-frame time vs bare AprilTag on the same frames"};
  double seconds = 10.0;
  app.add_option("--seconds", seconds, "measurement time, s");
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  CLI11_PARSE(app, argc, argv);
  orcamesh::vision::keep_frame_memory();  // frame loops reuse their buffers (frame_memory.hpp)
  const mesh::MeshConfig cfg = mesh_options.resolve();
  mesh::Participant participant(cfg, "detector_service_bench");

  std::mutex mutex;
  std::map<std::uint64_t, double> image_rx;               // stamp ns -> reception wall s
  std::map<std::uint64_t, sensor_msgs::msg::Image> images;  // kept for the bare run
  std::vector<double> service_ms;
  auto key = [](const builtin_interfaces::msg::Time& t) {
    return static_cast<std::uint64_t>(t.sec()) * 1000000000ULL + t.nanosec();
  };
  mesh::ReaderHandlers<sensor_msgs::msg::Image> hi;
  hi.on_sample = [&](const sensor_msgs::msg::Image& m, const mesh::SampleMeta&) {
    const double now = mesh::wall_now_s();
    std::lock_guard<std::mutex> lock(mutex);
    image_rx[key(m.header().stamp())] = now;
    if (images.size() < 600) images[key(m.header().stamp())] = m;
  };
  mesh::ReaderHandlers<orcamesh_msgs::msg::Detections> hd;
  hd.on_sample = [&](const orcamesh_msgs::msg::Detections& m, const mesh::SampleMeta&) {
    const double now = mesh::wall_now_s();
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = image_rx.find(key(m.header().stamp()));
    if (it != image_rx.end()) service_ms.push_back(1e3 * (now - it->second));
  };
  auto ri = participant.make_reader<sensor_msgs::msg::ImagePubSubType>(mesh::topics::camera_image,
                                                                      mesh::QosKind::sensor, std::move(hi));
  auto rd = participant.make_reader<orcamesh_msgs::msg::DetectionsPubSubType>(mesh::topics::detections,
                                                                             mesh::QosKind::control, std::move(hd));
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  ri = {};
  rd = {};

  std::lock_guard<std::mutex> lock(mutex);
  apriltag_family_t* fam = tag36h11_create();
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family_bits(td, fam, 2);
  td->quad_decimate = 1.0f;
  td->nthreads = 1;
  std::vector<double> bare_ms;
  for (auto& [k, m] : images) {
    if (m.encoding() != "mono8") continue;
    image_u8_t im{static_cast<int32_t>(m.width()), static_cast<int32_t>(m.height()), static_cast<int32_t>(m.step()),
                  m.data().data()};
    const auto t0 = std::chrono::steady_clock::now();
    zarray_t* d = apriltag_detector_detect(td, &im);
    bare_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    apriltag_detections_destroy(d);
  }
  apriltag_detector_destroy(td);
  tag36h11_destroy(fam);
  std::printf("frames images=%zu answered=%zu\n", image_rx.size(), service_ms.size());
  std::printf("service_path_ms median=%.3f p99=%.3f\n", percentile(service_ms, 0.5), percentile(service_ms, 0.99));
  std::printf("bare_apriltag_ms median=%.3f p99=%.3f\n", percentile(bare_ms, 0.5), percentile(bare_ms, 0.99));
  return 0;
}
