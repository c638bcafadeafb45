#include "orcamesh/vision/tag_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagStandard41h12.h>

namespace orcamesh::vision {
namespace {

void require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument("TagDetectorParams." + field + ": " + what);
}

struct FamilyOps {
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

bool family_ops(const std::string& name, FamilyOps& ops) {
  if (name == "tag36h11") ops = {tag36h11_create, tag36h11_destroy};
  else if (name == "tag25h9") ops = {tag25h9_create, tag25h9_destroy};
  else if (name == "tag16h5") ops = {tag16h5_create, tag16h5_destroy};
  else if (name == "tagStandard41h12") ops = {tagStandard41h12_create, tagStandard41h12_destroy};
  else return false;
  return true;
}

// Destroys a zarray of detections and the detections in it.
struct DetectionsDeleter {
  void operator()(zarray_t* z) const { apriltag_detections_destroy(z); }
};

}  // namespace

void TagDetectorParams::validate() const {
  FamilyOps ops{};
  require(family_ops(family, ops), "family",
          "unknown family '" + family + "' (tag36h11, tag25h9, tag16h5, tagStandard41h12)");
  require(std::isfinite(decimate) && decimate >= 1.0 && decimate <= 8.0, "decimate", "must be in [1, 8]");
  require(std::isfinite(quad_sigma) && quad_sigma >= 0.0 && quad_sigma <= 5.0, "quad_sigma", "must be in [0, 5]");
  require(threads >= 1 && threads <= 16, "threads", "must be in [1, 16]");
  require(std::isfinite(decode_sharpening) && decode_sharpening >= 0.0 && decode_sharpening <= 1.0,
          "decode_sharpening", "must be in [0, 1]");
  require(max_hamming >= 0 && max_hamming <= 2, "max_hamming", "must be in [0, 2]");
  require(std::isfinite(min_decision_margin) && min_decision_margin >= 0.0 && min_decision_margin <= 255.0,
          "min_decision_margin", "must be in [0, 255]");
  require(std::isfinite(default_tag_size_m) && default_tag_size_m > 0.0 && default_tag_size_m <= 10.0,
          "default_tag_size_m", "must be in (0, 10]");
  for (const auto& [id, size] : tag_sizes_m) {
    const std::string key = "tag_sizes_m[" + std::to_string(id) + "]";
    require(id >= 0, key, "tag id must be >= 0");
    require(std::isfinite(size) && size > 0.0 && size <= 10.0, key, "must be in (0, 10]");
  }
  for (const auto& [id, drone] : tag_to_drone) {
    const std::string key = "tag_to_drone[" + std::to_string(id) + "]";
    require(id >= 0, key, "tag id must be >= 0");
    require(!drone.empty(), key, "drone name must not be empty");
  }
  try {
    camera.validate();
  } catch (const std::invalid_argument& e) {
    std::string what = e.what();
    const std::string prefix = "CameraModel.";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    throw std::invalid_argument("TagDetectorParams.camera." + what);
  }
}

double distance_from_tag_size(const CameraModel& camera, const std::array<Eigen::Vector2d, 4>& corners_px,
                              const Eigen::Vector2d& centre_px, double tag_size_m, double* edge_norm) {
  double e[4];
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d d = corners_px[(k + 1) % 4] - corners_px[k];
    e[k] = std::hypot(d.x() / camera.fx_px, d.y() / camera.fy_px);
  }
  const double kept = std::max(0.5 * (e[0] + e[2]), 0.5 * (e[1] + e[3]));
  if (edge_norm != nullptr) *edge_norm = kept;
  if (!(kept > 0.0)) return std::numeric_limits<double>::infinity();
  const double depth_m = tag_size_m / kept;
  return depth_m * camera.ray(centre_px).norm();
}

struct TagDetector::Impl {
  FamilyOps ops{};
  apriltag_family_t* family = nullptr;
  apriltag_detector_t* detector = nullptr;

  ~Impl() {
    if (detector != nullptr) apriltag_detector_destroy(detector);
    if (family != nullptr) ops.destroy(family);
  }
};

TagDetector::TagDetector(TagDetectorParams params) : params_(std::move(params)), impl_(std::make_unique<Impl>()) {
  params_.validate();
  family_ops(params_.family, impl_->ops);
  impl_->family = impl_->ops.create();
  impl_->detector = apriltag_detector_create();
  if (impl_->family == nullptr || impl_->detector == nullptr) {
    throw std::runtime_error("TagDetector: AprilTag could not create the detector or family");
  }
  apriltag_detector_add_family_bits(impl_->detector, impl_->family, params_.max_hamming);
  impl_->detector->quad_decimate = static_cast<float>(params_.decimate);
  impl_->detector->quad_sigma = static_cast<float>(params_.quad_sigma);
  impl_->detector->nthreads = params_.threads;
  impl_->detector->refine_edges = params_.refine_edges;
  impl_->detector->decode_sharpening = params_.decode_sharpening;
}

TagDetector::~TagDetector() = default;
TagDetector::TagDetector(TagDetector&&) noexcept = default;
TagDetector& TagDetector::operator=(TagDetector&&) noexcept = default;

void TagDetector::set_camera(const CameraModel& camera) {
  TagDetectorParams p = params_;
  p.camera = camera;
  p.validate();
  params_.camera = camera;
}

DetectionFrame TagDetector::detect(const cv::Mat& grey, double stamp_s) {
  DetectionFrame out;
  out.stamp_s = stamp_s;
  const CameraModel& cam = params_.camera;
  if (grey.empty() || grey.type() != CV_8UC1 || grey.cols != cam.width_px || grey.rows != cam.height_px ||
      grey.dims != 2) {
    out.status = FrameStatus::kBadImage;
    return out;
  }
  // A view of the caller's pixels. AprilTag takes a non-const pointer but only reads the input
  // (decimation and blurring work on copies it makes itself).
  image_u8_t view{grey.cols, grey.rows, static_cast<int32_t>(grey.step[0]), const_cast<uint8_t*>(grey.ptr<uint8_t>(0))};
  std::unique_ptr<zarray_t, DetectionsDeleter> found(apriltag_detector_detect(impl_->detector, &view));
  const int n = zarray_size(found.get());
  out.detections.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(found.get(), i, &det);
    if (det->decision_margin < params_.min_decision_margin) {
      ++out.dropped_low_margin;
      continue;
    }
    TagDetection d;
    d.tag_id = det->id;
    if (const auto it = params_.tag_to_drone.find(det->id); it != params_.tag_to_drone.end()) {
      d.drone = it->second;
    } else if (params_.drop_unmapped_tags) {
      ++out.dropped_unmapped;
      continue;
    }
    d.centre_px = Eigen::Vector2d(det->c[0] - 0.5, det->c[1] - 0.5);
    for (int k = 0; k < 4; ++k) d.corners_px[k] = Eigen::Vector2d(det->p[k][0] - 0.5, det->p[k][1] - 0.5);
    d.decision_margin = det->decision_margin;
    d.hamming = det->hamming;
    const auto size_it = params_.tag_sizes_m.find(det->id);
    d.tag_size_m = size_it != params_.tag_sizes_m.end() ? size_it->second : params_.default_tag_size_m;
    double edge_norm = 0.0;
    d.distance_m = distance_from_tag_size(cam, d.corners_px, d.centre_px, d.tag_size_m, &edge_norm);
    d.edge_px = edge_norm * std::sqrt(cam.fx_px * cam.fy_px);
    out.detections.push_back(std::move(d));
  }
  return out;
}

}  // namespace orcamesh::vision
