#include "orcamesh/wire/detections.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "orcamesh/wire/bounds.hpp"
#include "orcamesh/wire/time.hpp"

namespace orcamesh::wire {

static_assert(kRigCameraBits == vision::kMaxRigCameras, "blind_cameras has a bit per rig camera");
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("encode_detections: " + what);
}

bool image_size_ok(long long w, long long h) {
  return w >= 1 && h >= 1 && w <= kCameraImageBounds.max_width_px && h <= kCameraImageBounds.max_height_px;
}

// Indices of the detections to send, in their order: all, or the kMaxDetections of highest margin.
std::vector<std::size_t> kept(const std::vector<vision::TagDetection>& d) {
  std::vector<std::size_t> idx(d.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  if (idx.size() <= kMaxDetections) return idx;
  std::stable_sort(idx.begin(), idx.end(),
                   [&](std::size_t a, std::size_t b) { return d[a].decision_margin > d[b].decision_margin; });
  idx.resize(kMaxDetections);
  std::sort(idx.begin(), idx.end());
  return idx;
}

}  // namespace

orcamesh_msgs::msg::Detections encode_detections(const vision::DetectionFrame& frame, const DetectionSource& source) {
  require(frame.status == vision::FrameStatus::kOk, "only processed frames (status kOk) are published");
  require(is_valid_drone_name(source.observer), "observer '" + source.observer + "' is not a valid drone name");
  require(is_valid_family_name(source.family), "family '" + source.family + "' is not a valid family name");
  require(image_size_ok(source.image_width_px, source.image_height_px), "image size outside the camera image bound");
  orcamesh_msgs::msg::Detections m;
  m.header().stamp(from_seconds(frame.stamp_s));
  m.header().frame_id(camera_frame(source.observer));
  m.drone(source.observer);
  m.image_width_px(static_cast<std::uint32_t>(source.image_width_px));
  m.image_height_px(static_cast<std::uint32_t>(source.image_height_px));
  require(frame.camera >= 0 && frame.camera <= kMaxRigCamera, "camera index outside [0, kMaxRigCamera]");
  m.camera(static_cast<std::uint32_t>(frame.camera));
  require(image_contrast_ok(frame.image_contrast), "image_contrast outside [0, 255]");
  m.image_contrast(static_cast<float>(frame.image_contrast));
  require(!frame.camera_blind || frame.detections.empty(), "camera_blind with detections");
  m.camera_blind(frame.camera_blind);
  const std::vector<std::size_t> idx = kept(frame.detections);
  m.detections().reserve(idx.size());
  for (std::size_t i : idx) {
    const vision::TagDetection& d = frame.detections[i];
    require(d.drone.empty() || is_valid_drone_name(d.drone),
            "detection of tag " + std::to_string(d.tag_id) + ": drone '" + d.drone + "' is not a valid drone name");
    require(d.tag_id >= 0, "detection with a negative tag id");
    orcamesh_msgs::msg::TagDetection t;
    t.tag_id(d.tag_id);
    t.other_drone(d.drone == source.observer ? std::string() : d.drone);
    t.family(source.family);
    t.center().x_px(d.centre_px.x());
    t.center().y_px(d.centre_px.y());
    for (std::size_t k = 0; k < 4; ++k) {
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

Decoded<DetectionsSample> decode_detections(const orcamesh_msgs::msg::Detections& m) {
  using D = Decoded<DetectionsSample>;
  const auto stamp = decode_stamp(m.header().stamp());
  if (!stamp) return D::refused("header.stamp malformed");
  if (m.detections().size() > kMaxDetections) {
    return D::refused(std::to_string(m.detections().size()) + " detections, more than " + std::to_string(kMaxDetections));
  }
  if (!image_size_ok(m.image_width_px(), m.image_height_px())) return D::refused("image size outside the camera image bound");
  if (m.camera() > static_cast<std::uint32_t>(kMaxRigCamera)) return D::refused("camera index above kMaxRigCamera");
  if (!image_contrast_ok(m.image_contrast())) return D::refused("image_contrast outside [0, 255]");
  if (m.camera_blind() && !m.detections().empty()) return D::refused("camera_blind with detections");
  DetectionsSample out;
  out.frame.camera = static_cast<int>(m.camera());
  out.frame.image_contrast = static_cast<double>(m.image_contrast());
  out.frame.camera_blind = m.camera_blind();
  out.source.observer = m.drone();
  out.source.image_width_px = static_cast<int>(m.image_width_px());
  out.source.image_height_px = static_cast<int>(m.image_height_px());
  if (!m.detections().empty()) out.source.family = m.detections().front().family();
  out.frame.stamp_s = *stamp;
  out.frame.detections.reserve(m.detections().size());
  for (std::size_t i = 0; i < m.detections().size(); ++i) {
    const orcamesh_msgs::msg::TagDetection& t = m.detections()[i];
    const std::string at = "detections[" + std::to_string(i) + "]: ";
    if (t.family() != out.source.family) return D::refused(at + "family differs from the frame's first detection");
    if (t.tag_id() < 0) return D::refused(at + "tag_id negative");
    if (!t.other_drone().empty() && (!is_valid_drone_name(t.other_drone()) || t.other_drone() == m.drone())) {
      return D::refused(at + "other_drone is neither empty nor a valid drone name other than the observer");
    }
    vision::TagDetection d;
    d.tag_id = t.tag_id();
    d.drone = t.other_drone();
    d.centre_px = Eigen::Vector2d(t.center().x_px(), t.center().y_px());
    for (std::size_t k = 0; k < 4; ++k) d.corners_px[k] = Eigen::Vector2d(t.corners()[k].x_px(), t.corners()[k].y_px());
    d.decision_margin = t.decision_margin();
    d.hamming = t.hamming();
    d.distance_m = t.distance_m();
    out.frame.detections.push_back(std::move(d));
  }
  return D::ok(std::move(out));
}

}  // namespace orcamesh::wire
