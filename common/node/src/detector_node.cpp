#include "orcamesh/node/detector_node.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace orcamesh::node {

void DetectorNodeParams::validate() const {
  core.validate();
  timing.validate();
  if (!std::isfinite(max_image_age_s) || max_image_age_s <= 0.0 || max_image_age_s > timing.max_stamp_age_s) {
    throw std::invalid_argument("DetectorNodeParams.max_image_age_s: must be in (0, timing.max_stamp_age_s]");
  }
  if (!std::isfinite(gap_reset_s) || gap_reset_s <= 0.0) {
    throw std::invalid_argument("DetectorNodeParams.gap_reset_s: must be finite and > 0");
  }
  if (camera < 0 || camera >= vision::kMaxRigCameras) {
    throw std::invalid_argument("DetectorNodeParams.camera: must be in [0, vision::kMaxRigCameras)");
  }
}

DetectorNodeCounters& DetectorNodeCounters::operator+=(const DetectorNodeCounters& o) {
  images_in += o.images_in;
  detected += o.detected;
  bad_images += o.bad_images;
  skipped_stamp_ahead += o.skipped_stamp_ahead;
  skipped_too_old += o.skipped_too_old;
  skipped_out_of_order += o.skipped_out_of_order;
  tracking_resets += o.tracking_resets;
  detections += o.detections;
  full_frame_searches += o.full_frame_searches;
  window_searches += o.window_searches;
  camera_info_seen += o.camera_info_seen;
  camera_info_mismatches += o.camera_info_mismatches;
  return *this;
}

DetectorNode::DetectorNode(DetectorNodeParams params)
    : params_((params.validate(), std::move(params))), detector_(params_.core) {}

std::optional<vision::DetectionFrame> DetectorNode::on_image(const cv::Mat& grey, double stamp_s, double now_s) {
  ++counters_.images_in;
  switch (timing::check_stamp(stamp_s, now_s, params_.timing.max_stamp_ahead_s, params_.max_image_age_s)) {
    case timing::StampCheck::kOk: break;
    case timing::StampCheck::kAhead: ++counters_.skipped_stamp_ahead; return std::nullopt;
    case timing::StampCheck::kTooOld:
    case timing::StampCheck::kNotFinite: ++counters_.skipped_too_old; return std::nullopt;
  }
  if (last_stamp_s_ && stamp_s <= *last_stamp_s_) {
    ++counters_.skipped_out_of_order;
    return std::nullopt;
  }
  if (last_stamp_s_ && stamp_s - *last_stamp_s_ > params_.gap_reset_s) {
    detector_.reset_tracking();
    ++counters_.tracking_resets;
  }
  last_stamp_s_ = stamp_s;
  vision::DetectionFrame f = detector_.detect(grey, stamp_s);
  f.camera = params_.camera;
  if (f.status != vision::FrameStatus::kOk) {
    ++counters_.bad_images;
    return std::nullopt;
  }
  ++counters_.detected;
  counters_.detections += f.detections.size();
  ++(f.search == vision::SearchMode::kWindows ? counters_.window_searches : counters_.full_frame_searches);
  return f;
}

namespace {
bool same_camera(const vision::CameraModel& a, const vision::CameraModel& b) {
  constexpr double tol_px = 1e-3;  // the simulator sends the scenario's numbers as doubles
  return a.width_px == b.width_px && a.height_px == b.height_px && std::abs(a.fx_px - b.fx_px) <= tol_px &&
         std::abs(a.fy_px - b.fy_px) <= tol_px && std::abs(a.cx_px - b.cx_px) <= tol_px &&
         std::abs(a.cy_px - b.cy_px) <= tol_px;
}
bool same_report(const std::optional<vision::CameraModel>& a, const std::optional<vision::CameraModel>& b) {
  return a.has_value() == b.has_value() && (!a || same_camera(*a, *b));
}
}  // namespace

CameraInfoCheck DetectorNode::on_camera_info(const std::optional<vision::CameraModel>& received) {
  ++counters_.camera_info_seen;
  if (received && same_camera(*received, params_.core.camera)) return CameraInfoCheck::kSame;
  ++counters_.camera_info_mismatches;
  for (const auto& seen : mismatches_seen_) {
    if (same_report(seen, received)) return CameraInfoCheck::kKnownMismatch;
  }
  // Remembered only to log each kind once: a peer sending ever-new camera_infos must not grow
  // memory or the scan; past the bound every mismatch is logged as new (still counted).
  if (mismatches_seen_.size() < kMaxRememberedMismatches) mismatches_seen_.push_back(received);
  return CameraInfoCheck::kNewMismatch;
}

}  // namespace orcamesh::node
