#pragma once
// AprilTag detector core: grey image in, per-frame detections out (also when none are found).
// No DDS; the detector service and the in-process trial runner both call this.
//
// Wraps the AprilTag 3.3 C library. Ownership: TagDetector owns one apriltag_detector_t
// (created in the constructor, destroyed in the destructor); its tag family, with the family's
// decode table, is the process's, shared by every detector of the same family and max_hamming
// and kept until the process ends (tag_detector.cpp: shared_family). detect() borrows the
// caller's cv::Mat for the duration of the call without copying it.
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
//
// Region-of-interest tracking (full_frame_period > 1), as tag trackers do to save CPU:
//   - The whole image is searched on every full_frame_period-th frame, and also whenever the
//     previous frame reported no detection, a tag reported by the frame before it was not found
//     again by a window search, the previous frame was bad, or set_camera()/reset() was called.
//   - On the other frames only windows around the tags reported by the previous frame are
//     searched: each window is the tag's corner bounding box grown on every side by
//     max(roi_margin_fraction * side, roi_margin_min_px), side = the box's larger extent, then
//     clipped to the image. Its origin is moved down (and its far edge up) to multiples of
//     4 x the decimation factor, so AprilTag's 4x4 threshold tiles and the decimation grid fall
//     on the same pixels as in a full-frame search: the quads come out the same up to AprilTag's
//     float storage of them (1e-5 px seen). refine_edges then samples the image at truncated
//     positions, and that rounding moves refined corners by a few hundredths of a pixel (on the
//     head-on frames: median 0, 90th percentile 0.07, max 0.12 px; tested < 0.2 px), the same
//     sensitivity a full-frame search has to a sub-ulp change of its quads. Overlapping windows are merged into their bounding box, so no
//     image area is searched twice, and the detections are de-duplicated by tag id anyway
//     (the larger decision margin is kept).
//   - Each window is searched at full resolution with the same settings (decimate, blur,
//     refinement) on a view of the caller's pixels (pointer offset, the full row stride, no
//     copy); coordinates are shifted back by the window origin, so every output is in full-image
//     OpenCV pixels and the distance model uses the full-image camera.
//   - Margin reasoning (defaults 0.5 and 24 px, 30 Hz camera, fx ~ 309 px for 640 px at 92 deg
//     HFOV): a tag of edge s at depth Z moving sideways at v moves fx * v / (30 Z) px per frame
//     while its side is fx * s / Z px, so motion / side = v / (30 s) whatever the depth: 0.5 for
//     v = 3 m/s and the scenarios' 0.2 m tags (62 px per frame at 0.5 m, 4 px at 8 m). The
//     24 px floor covers the observer's own rotation for small, far tags: fx * w / 30 px per
//     frame, 24 px at w = 2.3 rad/s. Approach along the axis grows the box by Z'/(30 Z) (20 %
//     at 3 m/s and 0.5 m, split on both sides). A tag that moves further is lost for one frame
//     and found again by the next frame's full-frame search.
//   - With full_frame_period = 1 every frame is a full-frame search and the output is bit for
//     bit the same as without tracking. New tags appear in the output at the latest
//     full_frame_period - 1 frames after they enter the view (66 ms at 30 Hz for 3).
//
// Camera health (blind_contrast_levels): a camera that faces the sun, or whose lens is fogged,
// still delivers frames at its rate, but stray light lifts every pixel towards white and the
// exposure control scales the scene down, so a tag's black and white come within a few grey
// levels of each other and nothing is ever decoded. "No tag in view" and "cannot see a tag"
// then look the same downstream, and a drone would trust a camera that cannot see. So every
// frame measures its contrast (image_contrast below: the spread between the 1st and 99th
// percentile of its grey levels) and is judged blind when it holds no detection and its
// contrast is below blind_contrast_levels. AprilTag decodes a bit by the side of a threshold
// halfway between the tag's black and white, and the detector keeps a tag only when its
// decision margin reaches min_decision_margin, so a tag needs its black and white about twice
// that margin apart; a frame whose grey levels lie within 20 of each other (the default) holds
// no tag the detector could keep, unless the tag fills under 1 % of the image, where the
// percentiles do not see it (a 41 px tag through glare 0.85 is still decoded, tested): a frame
// with a detection is never judged blind, so such a frame counts as seeing. A lit scene spreads
// wider: the simulator's sky to floor gradient alone spans 45 levels, and a back-lit one
// (veiling glare g of 0.85-0.97, scenario camera.backlit_*) 1-8. The judgement is per frame;
// the estimator asks it to hold for a while before it reports a camera blind
// (EstimatorParams::camera_blind_after_s).

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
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
  /// Search the whole image every full_frame_period-th frame and only windows around the
  /// previous frame's tags in between (see "Region-of-interest tracking" above), in [1, 30].
  /// 1 (default here) = the whole image every frame, the output of a detector without tracking.
  /// The experiment pipeline's default is 3 (drone::PipelineConfig::detector_full_frame_period).
  int full_frame_period = 1;
  /// Window margin around a tracked tag's corner bounding box, as a fraction of the box's
  /// larger side, in [0, 4] (default 0.5: a 0.2 m tag moving sideways at 3 m/s at 30 Hz).
  double roi_margin_fraction = 0.5;
  /// Smallest window margin, pixels, in [0, 1000] (default 24: the observer's own rotation up
  /// to ~2.3 rad/s at 30 Hz, and AprilTag's threshold tiles and white ring around small tags).
  double roi_margin_min_px = 24.0;
  /// A frame with no detection whose contrast (image_contrast) is below this many grey levels is
  /// judged blind (DetectionFrame::camera_blind; "Camera health" above), in [0, 255]; 0 never
  /// judges a frame blind.
  double blind_contrast_levels = 20.0;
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

/// What part of the image a detect() call searched.
enum class SearchMode {
  kFullFrame,  ///< the whole image (also for a bad image, where nothing was searched)
  kWindows,    ///< only windows around the previous frame's tags (region-of-interest tracking)
};

/// Cameras a drone's rig may have: DetectionFrame::camera is in [0, kMaxRigCameras).
inline constexpr int kMaxRigCameras = 8;

struct DetectionFrame {
  double stamp_s = 0.0;  ///< the image's measurement time, copied from the input
  /// Which camera of the drone's rig took the image (index into the rig, 0 = the first, the
  /// forward camera by default): the estimator places the detections with that camera's
  /// intrinsics and extrinsics. Set by the detector node (node::DetectorNodeParams::camera).
  int camera = 0;
  FrameStatus status = FrameStatus::kOk;
  SearchMode search = SearchMode::kFullFrame;
  int windows_searched = 0;          ///< merged windows searched (0 for a full-frame search)
  std::int64_t pixels_searched = 0;  ///< pixels handed to AprilTag (width x height summed)
  std::vector<TagDetection> detections;
  int dropped_low_margin = 0;  ///< candidates below min_decision_margin
  int dropped_unmapped = 0;    ///< ids absent from tag_to_drone (when drop_unmapped_tags)
  /// The image's contrast, grey levels in [0, 255] (image_contrast); 0 for a bad image.
  double image_contrast = 0.0;
  /// No detection and image_contrast below TagDetectorParams::blind_contrast_levels: this
  /// camera could not have seen a tag in this frame ("Camera health" above).
  bool camera_blind = false;
};

/// The contrast of a grey image (CV_8UC1, any size and stride): the 99th minus the 1st
/// percentile of its grey levels, sampled on every second pixel of every second row (a frame's
/// histogram at a quarter of the cost; a pattern finer than 2 px is not a tag's anyway), grey
/// levels in [0, 255]. 0 for an empty image or another type.
double image_contrast(const cv::Mat& grey);

/// Applies the distance model above to four OpenCV-pixel corners and a centre.
/// Returns the kept edge length in normalised units via edge_norm when non-null.
double distance_from_tag_size(const CameraModel& camera, const std::array<Eigen::Vector2d, 4>& corners_px,
                              const Eigen::Vector2d& centre_px, double tag_size_m, double* edge_norm = nullptr);

/// The outward normal of a tag's face (unit, camera optical frame, pointing to the camera's
/// side of the tag) from its four corners (AprilTag's order above, OpenCV pixels): the planar
/// pose of the square by OpenCV's IPPE (cv::solvePnPGeneric, SOLVEPNP_IPPE_SQUARE), the
/// better-reprojecting of its two solutions. The rotation of a square's pose does not depend on
/// its size, so none is needed. nullopt when a corner is not finite, the solver fails, or the
/// tag is seen edge-on (its normal within 5 degrees of perpendicular to the line of sight). A
/// square's pose has a mirror ambiguity about the line of sight that noise can flip when the
/// tag is small in the image or seen nearly face-on (where the two normals are close); the
/// estimator weighs the normal with that in mind (EstimatorParams::tag_normal_placement).
std::optional<Eigen::Vector3d> tag_normal_camera(const CameraModel& camera,
                                                 const std::array<Eigen::Vector2d, 4>& corners_px);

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
  /// Forgets the tracked tags (the next frame is a full-frame search).
  void set_camera(const CameraModel& camera);

  /// Forgets the tracked tags: the next frame is a full-frame search (e.g. after a gap in the
  /// image stream or a jump of the stamps).
  void reset_tracking();

  const TagDetectorParams& params() const { return params_; }

 private:
  struct Impl;
  TagDetectorParams params_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace orcamesh::vision
