#pragma once
// The detector service's endpoints and loop (orcamesh_detector's, linked only by it).
//
//   reads  rt/<drone>/camera/image        sensor_msgs/Image        sensor QoS (latest only)
//          rt/<drone>/camera/camera_info  sensor_msgs/CameraInfo   status QoS (checked, never applied)
//          and for every further camera of the drone's rig (world/rig.hpp) the same pair on
//          rt/<drone>/camera/<name>/image and .../camera_info, each detected by its own node
//     or   a camera device / video file through OpenCV VideoCapture (--source)
//   writes rt/<drone>/detections          orcamesh_msgs/Detections control QoS, one per detected
//                                         image, also when no tag was seen; each detection names
//                                         the drone its tag belongs to, each frame the rig
//                                         camera that took it
// The callback keeps only the newest image (a frame that arrives while one is detected replaces
// the unread one: counted as images_overwritten); the worker decodes (wire::decode_grey) and
// hands it to the node. Images the validator refuses (layout, sizes beyond 4096 px or 64 MiB)
// or stamped beyond the node's bounds, and camera_info stamped ahead, are refused at reception
// (mesh::stamp_guard), so they never displace a genuine image: rejected_samples counts them.
// Intrinsics: the scenario's camera, as the simulator renders and the estimator and the runner
// assume; a camera_info that differs is counted and logged once per camera, never applied.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/node/counters.hpp"
#include "orcamesh/node/detector_node.hpp"
#include "orcamesh/vision/frame_source.hpp"
#include "orcamesh/world/rig.hpp"

namespace orcamesh::detector_service {

/// Where the images come from: DDS (the simulator or a camera driver), or OpenCV.
struct Source {
  std::optional<vision::VideoFrameSource> video;  ///< empty: rt/<drone>/camera/image
  bool paced = false;                             ///< a file: played at its own rate
};

/// "dds", "device:N" or "file:PATH" for `camera`. Throws std::invalid_argument naming --source.
Source open_source(const std::string& source, const vision::CameraModel& camera);

struct LoopCounters {
  std::uint64_t images_overwritten = 0;  ///< images replaced in the latest-only slot unread
  std::uint64_t refused_decode = 0;      ///< images or stamps the wire decode refused
  std::uint64_t written = 0;             ///< detections written
  std::uint64_t write_failures = 0;
  std::uint64_t rejected_samples = 0;    ///< samples the readers' validators refused
  std::uint64_t file_late_restamps = 0;  ///< video frames played late, restamped to now (file: only)
  std::vector<double> detect_ms;         ///< the node's time per image (at most 100000)
  /// The fields in the counters line's order, median_detect_ms last (-1 without images).
  void add_to(node::CountersLine& line) const;
};

/// Runs `dets` (one node per camera of `rig`, camera c's at index c) until `stop`, the end of a
/// video or `duration_s` (> 0), writing detections on `participant` (the drone's namespace);
/// returns the counters. A video source (--source) feeds camera 0 alone. The newest image of
/// each camera is detected in camera order whenever any camera's image arrives.
LoopCounters run_detector(std::vector<node::DetectorNode>& dets, const std::vector<world::RigCamera>& rig,
                          Source& source, mesh::Participant& participant, const std::string& drone,
                          double duration_s, const mesh::ShutdownSignal& stop);

/// The counts of every camera's node together (the counters line's node fields).
node::DetectorNodeCounters total_counters(const std::vector<node::DetectorNode>& dets);

}  // namespace orcamesh::detector_service
