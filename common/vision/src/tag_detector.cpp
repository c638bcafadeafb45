#include "orcamesh/vision/tag_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagStandard41h12.h>
#include <opencv2/calib3d.hpp>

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

// A family with its decode table, built once per process for each family and error budget.
//
// AprilTag keeps the table in the family (apriltag_family_t::impl): 36.5 MB for tag36h11 with 2
// bits corrected, and about 90 ms to build on this 2-core VM. Building it for every detector made it the largest
// single cost of an in-process trial, where every camera of every drone gets a detector (24 in
// an eight-drone swap with three cameras). apriltag_detector_add_family_bits leaves a family
// whose table exists as it is, and decoding only reads the table, so detectors on any thread
// can share one. A detector must then let go of the family before apriltag_detector_destroy,
// which would free the table (destroy_sharing_detector below). The families live until the process
// ends, reachable from here.
apriltag_family_t* shared_family(const std::string& name, int max_hamming) {
  static auto* mutex = new std::mutex();  // like the map, never destroyed: detectors may outlive statics
  static auto* families = new std::map<std::pair<std::string, int>, apriltag_detector_t*>();
  const std::lock_guard<std::mutex> lock(*mutex);
  auto it = families->find({name, max_hamming});
  if (it == families->end()) {
    FamilyOps ops{};
    if (!family_ops(name, ops)) throw std::invalid_argument("TagDetector: unknown family " + name);  // validate() refuses it first
    apriltag_family_t* family = ops.create();
    apriltag_detector_t* holder = apriltag_detector_create();
    if (family == nullptr || holder == nullptr) {
      if (holder != nullptr) apriltag_detector_destroy(holder);
      if (family != nullptr) ops.destroy(family);
      throw std::runtime_error("TagDetector: AprilTag could not create the family " + name);
    }
    apriltag_detector_add_family_bits(holder, family, max_hamming);  // builds the table
    it = families->emplace(std::make_pair(name, max_hamming), holder).first;
  }
  apriltag_family_t* family = nullptr;
  zarray_get(it->second->tag_families, 0, &family);
  return family;
}

// Destroys a detector that uses a shared family, leaving the family and its table alone.
void destroy_sharing_detector(apriltag_detector_t* detector) {
  zarray_clear(detector->tag_families);
  apriltag_detector_destroy(detector);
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
  require(full_frame_period >= 1 && full_frame_period <= 30, "full_frame_period", "must be in [1, 30]");
  require(std::isfinite(blind_contrast_levels) && blind_contrast_levels >= 0.0 && blind_contrast_levels <= 255.0,
          "blind_contrast_levels", "must be in [0, 255]");
  require(std::isfinite(roi_margin_fraction) && roi_margin_fraction >= 0.0 && roi_margin_fraction <= 4.0,
          "roi_margin_fraction", "must be in [0, 4]");
  require(std::isfinite(roi_margin_min_px) && roi_margin_min_px >= 0.0 && roi_margin_min_px <= 1000.0,
          "roi_margin_min_px", "must be in [0, 1000]");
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

std::optional<Eigen::Vector3d> tag_normal_camera(const CameraModel& camera,
                                                 const std::array<Eigen::Vector2d, 4>& corners_px) {
  for (const Eigen::Vector2d& c : corners_px)
    if (!c.allFinite()) return std::nullopt;
  // SOLVEPNP_IPPE_SQUARE's object points, in its order. AprilTag's p[0..3] of a tag seen
  // upright are bottom-left, bottom-right, top-right, top-left: with the tag frame's x to the
  // right, y down and z away from the camera (OpenCV's camera axes for a tag seen face-on) they
  // are exactly these, so the face's outward normal is the tag frame's -z.
  const double h = 0.5;  // any size: the rotation is the same
  const std::vector<cv::Point3d> object{{-h, h, 0.0}, {h, h, 0.0}, {h, -h, 0.0}, {-h, -h, 0.0}};
  std::vector<cv::Point2d> image;
  for (const Eigen::Vector2d& c : corners_px) image.emplace_back(c.x(), c.y());
  const cv::Matx33d k(camera.fx_px, 0.0, camera.cx_px, 0.0, camera.fy_px, camera.cy_px, 0.0, 0.0, 1.0);
  std::vector<cv::Mat> rvecs, tvecs;
  std::vector<double> errors;
  try {
    const int n = cv::solvePnPGeneric(object, image, k, cv::noArray(), rvecs, tvecs, false, cv::SOLVEPNP_IPPE_SQUARE,
                                      cv::noArray(), cv::noArray(), errors);
    if (n < 1) return std::nullopt;
  } catch (const cv::Exception&) {
    return std::nullopt;
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < rvecs.size() && i < errors.size(); ++i)
    if (errors[i] < errors[best]) best = i;
  cv::Matx33d r;
  cv::Rodrigues(rvecs[best], r);
  const cv::Vec3d t(tvecs[best]);
  const Eigen::Vector3d normal(-r(0, 2), -r(1, 2), -r(2, 2));
  const Eigen::Vector3d to_camera = -Eigen::Vector3d(t[0], t[1], t[2]);
  if (!normal.allFinite() || !(to_camera.norm() > 0.0)) return std::nullopt;
  // Edge-on (or, by a wrong solution, facing away): no normal worth using.
  if (!(normal.normalized().dot(to_camera.normalized()) > std::sin(5.0 * M_PI / 180.0))) return std::nullopt;
  return normal.normalized();
}

double image_contrast(const cv::Mat& grey) {
  if (grey.empty() || grey.type() != CV_8UC1 || grey.dims != 2) return 0.0;
  std::array<std::int64_t, 256> histogram{};
  std::int64_t n = 0;
  for (int y = 0; y < grey.rows; y += 2) {
    const std::uint8_t* row = grey.ptr<std::uint8_t>(y);
    for (int x = 0; x < grey.cols; x += 2) ++histogram[row[x]];
    n += (grey.cols + 1) / 2;
  }
  // The grey levels below which lie at least 1 % and 99 % of the samples.
  const auto level_at = [&](double fraction) {
    const auto rank = static_cast<std::int64_t>(std::ceil(fraction * static_cast<double>(n)));
    std::int64_t seen = 0;
    for (int g = 0; g < 256; ++g) {
      seen += histogram[static_cast<std::size_t>(g)];
      if (seen >= std::max<std::int64_t>(rank, 1)) return g;
    }
    return 255;
  };
  return static_cast<double>(level_at(0.99) - level_at(0.01));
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
  apriltag_detector_t* detector = nullptr;  // with the process's shared family (shared_family)

  // Tracking state: the previous frame's reported tags and how many window searches followed
  // the last full-frame search.
  struct Tracked {
    int tag_id;
    double min_x, min_y, max_x, max_y;  // corner bounding box, OpenCV pixels
  };
  std::vector<Tracked> tracked;
  int windowed_since_full = 0;
  bool force_full = true;

  void forget() {
    tracked.clear();
    windowed_since_full = 0;
    force_full = true;
  }

  ~Impl() {
    if (detector != nullptr) destroy_sharing_detector(detector);
  }
};

TagDetector::TagDetector(TagDetectorParams params) : params_(std::move(params)), impl_(std::make_unique<Impl>()) {
  params_.validate();
  apriltag_family_t* family = shared_family(params_.family, params_.max_hamming);
  impl_->detector = apriltag_detector_create();
  if (impl_->detector == nullptr) throw std::runtime_error("TagDetector: AprilTag could not create the detector");
  apriltag_detector_add_family_bits(impl_->detector, family, params_.max_hamming);  // the table exists: only added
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
  impl_->forget();
}

void TagDetector::reset_tracking() { impl_->forget(); }

namespace {

// Pixel multiple on which a window's edges are put so that AprilTag's decimation grid and its
// 4x4 threshold tiles (on the decimated image) coincide with those of a full-frame search.
// AprilTag 3.3 decimates by 1.5 in blocks of 3 pixels and otherwise by the integer part.
int window_alignment_px(double decimate) {
  if (decimate == 1.5) return 12;
  return 4 * std::max(1, static_cast<int>(decimate));
}

struct Window {
  int x0, y0, x1, y1;  // [x0, x1) x [y0, y1), full-image pixels
  bool overlaps(const Window& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  void merge(const Window& o) {
    x0 = std::min(x0, o.x0);
    y0 = std::min(y0, o.y0);
    x1 = std::max(x1, o.x1);
    y1 = std::max(y1, o.y1);
  }
};

// Merges overlapping windows into their bounding boxes until no two overlap (a merged box may
// overlap a third window, hence the loop).
void merge_overlapping(std::vector<Window>& w) {
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t i = 0; i < w.size() && !merged; ++i) {
      for (std::size_t j = i + 1; j < w.size(); ++j) {
        if (w[i].overlaps(w[j])) {
          w[i].merge(w[j]);
          w.erase(w.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
          break;
        }
      }
    }
  }
}

}  // namespace

DetectionFrame TagDetector::detect(const cv::Mat& grey, double stamp_s) {
  DetectionFrame out;
  out.stamp_s = stamp_s;
  const CameraModel& cam = params_.camera;
  Impl& st = *impl_;
  if (grey.empty() || grey.type() != CV_8UC1 || grey.cols != cam.width_px || grey.rows != cam.height_px ||
      grey.dims != 2) {
    out.status = FrameStatus::kBadImage;
    st.forget();
    return out;
  }

  const bool full = params_.full_frame_period == 1 || st.force_full || st.tracked.empty() ||
                    st.windowed_since_full + 1 >= params_.full_frame_period;
  std::vector<Window> windows;
  if (full) {
    windows.push_back({0, 0, grey.cols, grey.rows});
  } else {
    const int align = window_alignment_px(params_.decimate);
    for (const Impl::Tracked& t : st.tracked) {
      const double side = std::max(t.max_x - t.min_x, t.max_y - t.min_y);
      const double margin = std::max(params_.roi_margin_fraction * side, params_.roi_margin_min_px);
      // Pixels whose centres lie within the grown box, then aligned outwards and clipped.
      int x0 = static_cast<int>(std::floor(t.min_x - margin));
      int y0 = static_cast<int>(std::floor(t.min_y - margin));
      int x1 = static_cast<int>(std::ceil(t.max_x + margin)) + 1;
      int y1 = static_cast<int>(std::ceil(t.max_y + margin)) + 1;
      x0 = std::clamp(x0, 0, grey.cols);
      y0 = std::clamp(y0, 0, grey.rows);
      x1 = std::clamp(x1, 0, grey.cols);
      y1 = std::clamp(y1, 0, grey.rows);
      x0 -= x0 % align;
      y0 -= y0 % align;
      x1 = std::min(grey.cols, x1 + (align - x1 % align) % align);
      y1 = std::min(grey.rows, y1 + (align - y1 % align) % align);
      if (x1 - x0 < 1 || y1 - y0 < 1) continue;
      windows.push_back({x0, y0, x1, y1});
    }
    merge_overlapping(windows);
    out.search = SearchMode::kWindows;
    out.windows_searched = static_cast<int>(windows.size());
  }

  const int32_t stride = static_cast<int32_t>(grey.step[0]);
  uint8_t* const base = const_cast<uint8_t*>(grey.ptr<uint8_t>(0));
  for (const Window& w : windows) {
    // A view of the caller's pixels (the window's first pixel, the full row stride). AprilTag
    // takes a non-const pointer but only reads the input (decimation and blurring work on
    // copies it makes itself).
    image_u8_t view{w.x1 - w.x0, w.y1 - w.y0, stride,
                    base + static_cast<std::ptrdiff_t>(w.y0) * stride + w.x0};
    out.pixels_searched += static_cast<std::int64_t>(view.width) * view.height;
    const double ox = static_cast<double>(w.x0) - 0.5, oy = static_cast<double>(w.y0) - 0.5;
    std::unique_ptr<zarray_t, DetectionsDeleter> found(apriltag_detector_detect(st.detector, &view));
    const int n = zarray_size(found.get());
    out.detections.reserve(out.detections.size() + static_cast<std::size_t>(n));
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
      d.centre_px = Eigen::Vector2d(det->c[0] + ox, det->c[1] + oy);
      for (int k = 0; k < 4; ++k) d.corners_px[k] = Eigen::Vector2d(det->p[k][0] + ox, det->p[k][1] + oy);
      d.decision_margin = det->decision_margin;
      d.hamming = det->hamming;
      const auto size_it = params_.tag_sizes_m.find(det->id);
      d.tag_size_m = size_it != params_.tag_sizes_m.end() ? size_it->second : params_.default_tag_size_m;
      double edge_norm = 0.0;
      d.distance_m = distance_from_tag_size(cam, d.corners_px, d.centre_px, d.tag_size_m, &edge_norm);
      d.edge_px = edge_norm * std::sqrt(cam.fx_px * cam.fy_px);
      out.detections.push_back(std::move(d));
    }
  }

  if (!full) {
    // One detection per id (the larger decision margin), in id order as AprilTag reports them.
    std::stable_sort(out.detections.begin(), out.detections.end(), [](const TagDetection& a, const TagDetection& b) {
      return a.tag_id != b.tag_id ? a.tag_id < b.tag_id : a.decision_margin > b.decision_margin;
    });
    out.detections.erase(std::unique(out.detections.begin(), out.detections.end(),
                                     [](const TagDetection& a, const TagDetection& b) { return a.tag_id == b.tag_id; }),
                         out.detections.end());
  }

  // Tracking state for the next frame.
  bool lost = false;
  if (!full) {
    for (const Impl::Tracked& t : st.tracked) {
      lost = lost || std::none_of(out.detections.begin(), out.detections.end(),
                                  [&](const TagDetection& d) { return d.tag_id == t.tag_id; });
    }
  }
  st.windowed_since_full = full ? 0 : st.windowed_since_full + 1;
  st.force_full = lost;
  st.tracked.clear();
  if (params_.full_frame_period > 1) {
    for (const TagDetection& d : out.detections) {
      Impl::Tracked t{d.tag_id, d.corners_px[0].x(), d.corners_px[0].y(), d.corners_px[0].x(), d.corners_px[0].y()};
      for (const Eigen::Vector2d& c : d.corners_px) {
        t.min_x = std::min(t.min_x, c.x());
        t.min_y = std::min(t.min_y, c.y());
        t.max_x = std::max(t.max_x, c.x());
        t.max_y = std::max(t.max_y, c.y());
      }
      st.tracked.push_back(t);
    }
  }
  out.image_contrast = image_contrast(grey);
  out.camera_blind = out.detections.empty() && out.image_contrast < params_.blind_contrast_levels;
  return out;
}

}  // namespace orcamesh::vision
