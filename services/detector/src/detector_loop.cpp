#include "detector_loop.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <thread>

#include <spdlog/spdlog.h>

#include "orcamesh/node/timing.hpp"
#include "orcamesh/wire/wire.hpp"

namespace orcamesh::detector_service {

namespace {
// A video frame played this late is restamped to now: half the age at which the node drops an
// image as too old (node::timing::kMaxImageAge_s), so a stall never costs a frame of the file.
constexpr double kFileLateRestamp_s = 0.5 * node::timing::kMaxImageAge_s;
}  // namespace

Source open_source(const std::string& source, const vision::CameraModel& camera) {
  Source s;
  if (source.rfind("device:", 0) == 0) {
    s.video = vision::VideoFrameSource::open_device(std::stoi(source.substr(7)), [] { return mesh::wall_now_s(); },
                                                    camera.width_px, camera.height_px);
  } else if (source.rfind("file:", 0) == 0) {
    s.video = vision::VideoFrameSource::open_file(source.substr(5));  // stamped as it plays (run_detector)
    s.paced = true;
  } else if (source != "dds") {
    throw std::invalid_argument("--source: expected dds, device:N or file:PATH, got '" + source + "'");
  }
  return s;
}

void LoopCounters::add_to(node::CountersLine& line) const {
  line.add("images_overwritten", static_cast<double>(images_overwritten));
  line.add("refused_decode", static_cast<double>(refused_decode)).add("written", static_cast<double>(written));
  line.add("write_failures", static_cast<double>(write_failures));
  line.add("rejected_samples", static_cast<double>(rejected_samples));
  line.add("file_late_restamps", static_cast<double>(file_late_restamps));
  std::vector<double> sorted = detect_ms;
  std::sort(sorted.begin(), sorted.end());
  line.add("median_detect_ms", sorted.empty() ? -1.0 : sorted[sorted.size() / 2]);
}

node::DetectorNodeCounters total_counters(const std::vector<node::DetectorNode>& dets) {
  node::DetectorNodeCounters sum;
  for (const node::DetectorNode& d : dets) sum += d.counters();
  return sum;
}

namespace {

// One camera of the rig on the mesh: its latest-only slots and readers.
struct CameraInput {
  mesh::Latest<sensor_msgs::msg::Image> image_slot;
  mesh::Latest<sensor_msgs::msg::CameraInfo> info_slot;
  mesh::Reader<sensor_msgs::msg::ImagePubSubType> image_r;
  mesh::Reader<sensor_msgs::msg::CameraInfoPubSubType> info_r;
};

// Opens camera c's readers; every image also wakes the worker (`wake`).
void open_camera(CameraInput& in, std::size_t c, const world::RigCamera& camera, const node::DetectorNodeParams& params,
                 mesh::Participant& participant, mesh::Latest<std::size_t>& wake) {
  mesh::ReaderHandlers<sensor_msgs::msg::Image> hi;
  // The frame's pixels change hands without a copy on the DDS thread (Latest::exchange; the
  // worker gives each buffer back once detected).
  hi.on_sample_swap = [&in, &wake, c](sensor_msgs::msg::Image& m, const mesh::SampleMeta&) {
    in.image_slot.exchange(m);
    wake.put(c);
  };
  // The node's stamp bounds, at reception too: an image stamped ahead or too old never
  // displaces a genuine one from the latest-only slot (the node judges again at the take).
  hi.validate = mesh::stamp_guard<sensor_msgs::msg::Image>(params.timing.max_stamp_ahead_s, params.max_image_age_s);
  in.image_r = participant.make_reader<sensor_msgs::msg::ImagePubSubType>(
      mesh::topics::rig_camera_image(c, camera.name), mesh::QosKind::sensor, std::move(hi));
  mesh::ReaderHandlers<sensor_msgs::msg::CameraInfo> hc;
  hc.on_sample = [&in](const sensor_msgs::msg::CameraInfo& m, const mesh::SampleMeta&) { in.info_slot.put(m); };
  // Latched (a late joiner gets an old one): only stamps ahead are refused.
  hc.validate = mesh::stamp_guard<sensor_msgs::msg::CameraInfo>(params.timing.max_stamp_ahead_s);
  in.info_r = participant.make_reader<sensor_msgs::msg::CameraInfoPubSubType>(
      mesh::topics::rig_camera_info(c, camera.name), mesh::QosKind::status, std::move(hc));
}

void check_camera_info(node::DetectorNode& det, CameraInput& in, const std::string& drone, const std::string& camera) {
  auto info = in.info_slot.try_take();
  if (!info) return;
  const auto cam = wire::decode_camera_info(*info);
  if (det.on_camera_info(cam ? std::optional<vision::CameraModel>(*cam) : std::nullopt) ==
      node::CameraInfoCheck::kNewMismatch) {
    spdlog::warn("detector[{}]: camera {} camera_info {}x{} fx={} fy={} cx={} cy={} px{} differs from the scenario's "
                 "camera; keeping the scenario's (fix the scenario's camera: / rig: section)", drone, camera,
                 info->width(), info->height(), info->k()[0], info->k()[4], info->k()[2], info->k()[5],
                 cam ? "" : " (invalid)");
  }
}

}  // namespace

LoopCounters run_detector(std::vector<node::DetectorNode>& dets, const std::vector<world::RigCamera>& rig,
                          Source& source, mesh::Participant& participant, const std::string& drone,
                          double duration_s, const mesh::ShutdownSignal& stop) {
  if (dets.empty() || dets.size() != rig.size()) {
    throw std::invalid_argument("run_detector: one detector node per rig camera");
  }
  auto writer = participant.make_writer<orcamesh_msgs::msg::DetectionsPubSubType>(mesh::topics::detections,
                                                                                 mesh::QosKind::control);
  mesh::Latest<std::size_t> wake;
  std::vector<std::unique_ptr<CameraInput>> inputs;
  if (!source.video) {
    for (std::size_t c = 0; c < rig.size(); ++c) {
      inputs.push_back(std::make_unique<CameraInput>());
      open_camera(*inputs.back(), c, rig[c], dets[c].params(), participant, wake);
    }
  }

  LoopCounters c;
  cv::Mat storage;
  auto detect = [&](node::DetectorNode& det, const cv::Mat& grey, double stamp_s) {
    const vision::CameraModel& camera = det.params().core.camera;
    const wire::DetectionSource src{drone, det.params().core.family, camera.width_px, camera.height_px};
    const auto t0 = std::chrono::steady_clock::now();
    const std::optional<vision::DetectionFrame> f = det.on_image(grey, stamp_s, mesh::wall_now_s());
    if (!f) return;
    if (c.detect_ms.size() < 100000) {
      c.detect_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    (writer.write(wire::encode_detections(*f, src)) ? c.written : c.write_failures) += 1;
  };
  const auto start = std::chrono::steady_clock::now();
  const auto running = [&] {
    return !stop.requested() &&
           (duration_s <= 0.0 || std::chrono::steady_clock::now() - start < std::chrono::duration<double>(duration_s));
  };
  std::optional<double> file_offset_s;  // a file plays from its first frame's read on
  while (running()) {
    if (source.video) {
      vision::GreyFrame frame;
      if (!source.video->read(frame)) break;
      if (source.paced) {  // play at the file's own rate, stamped as it plays
        if (!file_offset_s) file_offset_s = mesh::wall_now_s() - frame.stamp_s;
        frame.stamp_s += *file_offset_s;
        const double wait_s = frame.stamp_s - mesh::wall_now_s();
        if (wait_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(std::min(wait_s, 1.0)));
        // Played late (the machine stalled the player): a video has no capture time to keep, so
        // play on from now rather than hand the node a frame it must drop as too old.
        // (Judged after the sleep: the stall may have been in it.)
        if (const double late_s = mesh::wall_now_s() - frame.stamp_s; late_s > kFileLateRestamp_s) {
          *file_offset_s += late_s;
          frame.stamp_s += late_s;
          ++c.file_late_restamps;
        }
      }
      detect(dets[0], frame.image, frame.stamp_s);
      continue;
    }
    for (std::size_t k = 0; k < inputs.size(); ++k) check_camera_info(dets[k], *inputs[k], drone, rig[k].name);
    if (!wake.wait_take(std::chrono::milliseconds(100))) continue;
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      std::optional<sensor_msgs::msg::Image> img = inputs[k]->image_slot.try_take();
      if (!img) continue;
      const auto grey = wire::decode_grey(*img, storage);
      const auto stamp = wire::decode_stamp(img->header().stamp());
      if (grey && stamp) {
        detect(dets[k], *grey, *stamp);
      } else {
        ++c.refused_decode;
      }
      inputs[k]->image_slot.give_back(std::move(*img));  // the next frame is read into it
    }
  }
  wake.close();
  for (auto& in : inputs) {
    in->image_slot.close();
    in->info_slot.close();
    c.images_overwritten += in->image_slot.overwritten();
  }
  c.rejected_samples = mesh::rejected_samples(participant.stats());
  return c;
}

}  // namespace orcamesh::detector_service
