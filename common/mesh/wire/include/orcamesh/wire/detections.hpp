#pragma once
// orcamesh_msgs/Detections <-> vision::DetectionFrame: what one drone's detector found in one
// camera frame, each detection carrying the drone it belongs to (TagDetection.other_drone,
// decided once by the detector's tag id -> drone map), so no reader needs that map.
//
// On the wire per detection: tag_id, other_drone (vision::TagDetection::drone), family, centre
// and corners (OpenCV pixels), decision margin, hamming, distance_m; per frame: the stamp
// (DetectionFrame::stamp_s), the observer, the image size and the rig camera that took it
// (DetectionFrame::camera, [0, kMaxRigCamera]) and its health in it (image_contrast, [0, 255],
// as a float; camera_blind). Not on the wire, so default
// after decode: TagDetection::tag_size_m and edge_px, DetectionFrame::search,
// windows_searched, pixels_searched and the dropped_* counts; status is always kOk (only
// processed frames are published).

#include <string>

#include "orcamesh/vision/tag_detector.hpp"
#include "orcamesh/wire/decoded.hpp"
#include "orcamesh_msgs/msg/Detections.h"

namespace orcamesh::wire {

/// The largest rig camera index a Detections sample may name.
inline constexpr int kMaxRigCamera = vision::kMaxRigCameras - 1;

/// Who detected a frame, and in which image.
struct DetectionSource {
  std::string observer;     ///< the observing drone (Detections.drone): a valid drone name
  std::string family;       ///< tag family of every detection (TagDetectorParams::family)
  int image_width_px = 0;   ///< size of the detected image, px, within kCameraImageBounds
  int image_height_px = 0;
};

/// A decoded Detections sample. source.family is the detections' family ("" for an empty
/// frame: the wire carries it per detection).
struct DetectionsSample {
  DetectionSource source;
  vision::DetectionFrame frame;
};

/// The Detections of `frame` (stamped frame.stamp_s, frame camera_frame(source.observer)).
/// A detection of the observer's own drone (a reflection of its own tag) is sent with
/// other_drone "" (the estimator ignores both). With more than kMaxDetections detections, the
/// kMaxDetections of highest decision margin are sent, in their order. Throws
/// std::invalid_argument (a sender's bug) for a frame whose status is not kOk, a bad stamp, an
/// invalid observer, family or image size, an image_contrast outside [0, 255], camera_blind
/// with detections, or a detection whose drone is neither "" nor a valid drone name.
orcamesh_msgs::msg::Detections encode_detections(const vision::DetectionFrame& frame, const DetectionSource& source);

/// The frame and its source. Refused (never throws) for a malformed stamp, more than
/// kMaxDetections detections, an image_contrast outside [0, 255] (or NaN), camera_blind with
/// detections, detections of different families, a negative tag id, or an other_drone that is neither "" nor a valid drone name other than the observer. Finite
/// pixels and ranges are the validator's and the estimator's to check.
Decoded<DetectionsSample> decode_detections(const orcamesh_msgs::msg::Detections& m);

}  // namespace orcamesh::wire
