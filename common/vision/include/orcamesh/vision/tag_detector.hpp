#pragma once
// AprilTag detector core: grey image in, per-frame detections out (also when none are found).
// No DDS; the detector service and the in-process trial runner both call this.
//
// Wraps the AprilTag 3.3 C library. Ownership: TagDetector owns one apriltag_detector_t and
// one tag family (created in the constructor, destroyed in the destructor, never shared);
// detect() borrows the caller's cv::Mat for the duration of the call without copying it.
//
// Pixel convention of every output: OpenCV's (centre of pixel (0,0) at (0,0)). AprilTag puts
// the centre of pixel (0,0) at (0.5, 0.5); the wrapper subtracts 0.5 from its coordinates.
//
// Tag size: the edge length of the tag's black border square (AprilTag's "tag size"
// convention: the outer white ring is not counted), metres.
//
// Distance model (as the AR.Drone SDK did, from the tag's size in pixels; no pose solver):
//   1. Each corner-to-corner edge k (k = 0..3) is measured in normalised image units,
//        e_k = || ((u_{k+1} - u_k) / fx, (v_{k+1} - v_k) / fy) ||,
//      so non-square pixels are handled.
//   2. Opposite edges are averaged, e_a = (e_0 + e_2) / 2 and e_b = (e_1 + e_3) / 2, and the
//      larger pair is kept: e = max(e_a, e_b). A tag turned about one of its axes foreshortens
//      only the edges across that axis, so the kept pair stays close to the unturned size.
//   3. The tag is modelled as a square of side s facing the camera (plane perpendicular to the
//      optical axis) at depth Z = s / e, and the distance is the range to the tag centre along
//      the ray through the detected centre (u_c, v_c):
//        d = Z * || ((u_c - cx) / fx, (v_c - cy) / fy, 1) ||.
//   Equivalently, on the optical axis: d = f * s / edge_px. The error grows with the tag's
//   obliquity (a tag turned by a about both axes reads ~1/cos(a) too far) and with pixel noise
//   on small tags (relative error ~ corner noise / edge_px).

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "orcamesh/vision/camera.hpp"

namespace orcamesh::vision {

struct TagDetectorParams {
  /// Tag family name: "tag36h11" (default), "tag25h9", "tag16h5", "tagStandard41h12".
  std::string family = "tag36h11";
  /// Quad detection on an image decimated by this factor, in [1, 8]. 1 = full resolution
  /// (best corners and range for small tags); 2 is about 3x faster. Corners are refined on the
  /// full image when refine_edges is true.
  double decimate = 1.0;
  /// Gaussian blur sigma (pixels) before quad detection, in [0, 5]. 0 = none; ~0.8 helps on
  /// noisy images.
  double quad_sigma = 0.0;
  /// Detector worker threads, in [1, 16].
  int threads = 1;
  /// Snap quad edges to strong gradients of the full-resolution image.
  bool refine_edges = true;
  /// Sharpening of the decoded image, in [0, 1] (AprilTag's default 0.25).
  double decode_sharpening = 0.25;
  /// Bit errors corrected when decoding, in [0, 2]. More finds damaged tags and more false ones.
  int max_hamming = 2;
  /// Detections whose decision margin is below this are dropped (counted), in [0, 255].
  double min_decision_margin = 20.0;
  /// Tag edge (black square) used for ids absent from tag_sizes_m, metres, in (0, 10].
  double default_tag_size_m = 0.15;
  /// Per-id tag edge, metres, each in (0, 10]; ids must be >= 0.
  std::map<int, double> tag_sizes_m;
  /// Which drone carries which tag id (a drone may carry several, one per hull face).
  std::map<int, std::string> tag_to_drone;
  /// When true, detections of ids absent from tag_to_drone are dropped (counted); when false
  /// they are kept with an empty drone name.
  bool drop_unmapped_tags = false;
  /// Intrinsics of the images passed to detect().
  CameraModel camera;

  /// Throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

struct TagDetection {
  int tag_id = -1;
  std::string drone;  ///< from tag_to_drone; empty when the id is not mapped
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  ///< projective centre, OpenCV pixels
  /// Corners of the black square in OpenCV pixels, in AprilTag's order (p[0..3]); for a tag seen
  /// upright: bottom-left, bottom-right, top-right, top-left (tested).
  std::array<Eigen::Vector2d, 4> corners_px{};
  double decision_margin = 0.0;  ///< AprilTag's decoding quality (grey levels)
  int hamming = 0;               ///< bits corrected
  double tag_size_m = 0.0;       ///< size used for the distance
  double edge_px = 0.0;          ///< kept edge length (step 2 of the model) times sqrt(fx*fy)
  double distance_m = 0.0;       ///< range camera centre -> tag centre (model above)
};

enum class FrameStatus {
  kOk,        ///< image processed (detections may be empty)
  kBadImage,  ///< not CV_8UC1, empty, or not the camera's width x height; nothing detected
};

struct DetectionFrame {
  double stamp_s = 0.0;  ///< the image's measurement time, copied from the input
  FrameStatus status = FrameStatus::kOk;
  std::vector<TagDetection> detections;
  int dropped_low_margin = 0;  ///< candidates below min_decision_margin
  int dropped_unmapped = 0;    ///< ids absent from tag_to_drone (when drop_unmapped_tags)
};

/// Applies the distance model above to four OpenCV-pixel corners and a centre.
/// Returns the kept edge length in normalised units via edge_norm when non-null.
double distance_from_tag_size(const CameraModel& camera, const std::array<Eigen::Vector2d, 4>& corners_px,
                              const Eigen::Vector2d& centre_px, double tag_size_m, double* edge_norm = nullptr);

class TagDetector {
 public:
  /// Validates params (std::invalid_argument naming the field) and creates the detector.
  explicit TagDetector(TagDetectorParams params);
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;
  TagDetector(TagDetector&&) noexcept;
  TagDetector& operator=(TagDetector&&) noexcept;

  /// Detects tags in `grey` (CV_8UC1, camera.width_px x camera.height_px; any row stride).
  /// The image is read in place, never copied or written. Thread-compatible, not thread-safe.
  DetectionFrame detect(const cv::Mat& grey, double stamp_s);

  /// Replaces the intrinsics (e.g. from a camera-info sample); throws like validate().
  void set_camera(const CameraModel& camera);

  const TagDetectorParams& params() const { return params_; }

 private:
  struct Impl;
  TagDetectorParams params_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace orcamesh::vision
