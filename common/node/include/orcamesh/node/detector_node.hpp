#pragma once
// The detector service's decisions about time, DDS-free: which images to detect, and when
// to forget the tags it tracks. The service shell (orcamesh_detector) and the in-process trial
// runner both run this node around one vision::TagDetector.
//
// Per image (grey, its measurement stamp, the clock now_s when the node takes it):
//   - a stamp not finite, ahead of now_s by more than timing.max_stamp_ahead_s, or older than
//     max_image_age_s (0.1 s: the estimator refuses detections that old) is skipped and
//     counted: detecting it would cost a frame's CPU for detections nobody may use;
//   - a stamp not newer than the previous image's is skipped (out of order, or a duplicate);
//   - a gap of more than gap_reset_s since the previous image (the camera or the sim stopped
//     or restarted) makes the next search a full-frame one (TagDetector::reset_tracking):
//     windows around tags of a frame that old would miss them;
//   - otherwise the image is detected: one DetectionFrame per detected image, also when no tag
//     was seen (the estimator learns "nobody in view").
// Thread-compatible.

#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "orcamesh/node/timing.hpp"
#include "orcamesh/vision/tag_detector.hpp"

namespace orcamesh::node {

struct DetectorNodeParams {
  vision::TagDetectorParams core;
  timing::NodeTiming timing;
  double max_image_age_s = timing::kMaxImageAge_s;  ///< (0, timing.max_stamp_age_s]
  double gap_reset_s = 0.5;                         ///< > 0
  /// Which camera of the drone's rig this node detects, [0, 7]: written into every frame it
  /// returns (DetectionFrame::camera). A drone runs one node per camera of its rig.
  int camera = 0;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

struct DetectorNodeCounters {
  std::uint64_t images_in = 0;          ///< every on_image call
  std::uint64_t detected = 0;           ///< frames returned (status ok)
  std::uint64_t bad_images = 0;         ///< refused by the core (size, type)
  std::uint64_t skipped_stamp_ahead = 0;
  std::uint64_t skipped_too_old = 0;    ///< also non-finite stamps
  std::uint64_t skipped_out_of_order = 0;
  std::uint64_t tracking_resets = 0;    ///< gaps longer than gap_reset_s
  std::uint64_t detections = 0;         ///< tags in the returned frames
  std::uint64_t full_frame_searches = 0, window_searches = 0;
  std::uint64_t camera_info_seen = 0, camera_info_mismatches = 0;
  /// Field by field: the counts of a drone's detector nodes, one per rig camera, together.
  DetectorNodeCounters& operator+=(const DetectorNodeCounters& o);
};

/// What a received camera_info says against the detector's camera (the scenario's).
enum class CameraInfoCheck {
  kSame,           ///< size and K within 1e-3 px
  kNewMismatch,    ///< differs, in a way not seen before (the shell logs it once)
  kKnownMismatch,  ///< differs as an earlier one did
};

class DetectorNode {
 public:
  /// Throws std::invalid_argument for bad params.
  explicit DetectorNode(DetectorNodeParams params);

  /// Detections of `grey` (CV_8UC1, the camera's size) taken at now_s; nullopt when skipped
  /// or refused (see above; counted).
  std::optional<vision::DetectionFrame> on_image(const cv::Mat& grey, double stamp_s, double now_s);

  /// A received camera_info, decoded (nullopt: it was invalid). Never applied: the detector,
  /// the estimator and the runner use one camera model, the scenario's. Counted.
  CameraInfoCheck on_camera_info(const std::optional<vision::CameraModel>& received);

  const DetectorNodeParams& params() const { return params_; }
  const vision::TagDetector& detector() const { return detector_; }
  const DetectorNodeCounters& counters() const { return counters_; }

 private:
  DetectorNodeParams params_;
  vision::TagDetector detector_;
  DetectorNodeCounters counters_;
  std::optional<double> last_stamp_s_;
  static constexpr std::size_t kMaxRememberedMismatches = 16;
  std::vector<std::optional<vision::CameraModel>> mismatches_seen_;  // at most 16 kinds
};

}  // namespace orcamesh::node
