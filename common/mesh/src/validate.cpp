#include "orcamesh/mesh/validate.hpp"

#include <cmath>
#include <set>
#include <string>
#include <string_view>

#include "orcamesh/mesh/topics.hpp"
#include "orcamesh/wire/bounds.hpp"
#include "orcamesh/wire/image.hpp"
#include "orcamesh/wire/time.hpp"

namespace orcamesh::mesh {
namespace {

bool finite(double v) { return std::isfinite(v); }
bool finite(const geometry_msgs::msg::Vector3& v) { return finite(v.x()) && finite(v.y()) && finite(v.z()); }
bool finite(const geometry_msgs::msg::Point& v) { return finite(v.x()) && finite(v.y()) && finite(v.z()); }
template <std::size_t N>
bool finite(const std::array<double, N>& a) {
  for (double v : a) {
    if (!finite(v)) return false;
  }
  return true;
}
bool finite(const std::vector<double>& a) {
  for (double v : a) {
    if (!finite(v)) return false;
  }
  return true;
}

Rejection unit_quaternion(const geometry_msgs::msg::Quaternion& q, const std::string& what) {
  if (!finite(q.x()) || !finite(q.y()) || !finite(q.z()) || !finite(q.w())) return what + " not finite";
  const double n = std::sqrt(q.x() * q.x() + q.y() * q.y() + q.z() * q.z() + q.w() * q.w());
  if (std::abs(n - 1.0) > 1e-3) return what + " not of unit length (|q| = " + std::to_string(n) + ")";
  return std::nullopt;
}

// A received string shown in a reason: at most 40 characters (a hostile one may be huge).
std::string shown(const std::string& s) { return s.size() <= 40 ? s : s.substr(0, 40) + "..."; }

Rejection header(const std_msgs::msg::Header& h, const std::string& expected_frame) {
  if (auto r = wire::check_stamp(h.stamp(), "header.stamp")) return r;
  if (h.frame_id() != expected_frame) {
    return "header.frame_id '" + shown(h.frame_id()) + "' is not the expected '" + expected_frame + "'";
  }
  return std::nullopt;
}

// `count` elements of `what` within the IDL's bound.
Rejection bounded(std::size_t count, std::size_t bound, const char* what) {
  if (count > bound) return std::string(what) + ": " + std::to_string(count) + " elements, more than " + std::to_string(bound);
  return std::nullopt;
}

// The drone another drone's field names: "" (unknown) or a valid drone name, never the observer.
Rejection other_drone(const std::string& other, const ValidationContext& ctx, const std::string& at) {
  if (other.empty()) return std::nullopt;
  if (!wire::is_valid_drone_name(other)) return at + "other_drone '" + shown(other) + "' is not a valid drone name";
  if (other == ctx.drone) return at + "other_drone is the observer itself";
  return std::nullopt;
}

bool image_size_ok(std::uint32_t w, std::uint32_t h) {
  return w >= 1 && h >= 1 && w <= wire::kCameraImageBounds.max_width_px && h <= wire::kCameraImageBounds.max_height_px;
}

Rejection drone_field(const std::string& drone, const ValidationContext& ctx) {
  if (drone != ctx.drone) return "drone '" + shown(drone) + "' is not the topic's namespace '" + ctx.drone + "'";
  return std::nullopt;
}

}  // namespace

Rejection check(const sensor_msgs::msg::Image& m, const ValidationContext& ctx) {
  if (auto r = header(m.header(), ctx.drone + "/camera_optical")) return r;
  return wire::check_image_layout(m, wire::kCameraImageBounds);
}

Rejection check(const sensor_msgs::msg::CameraInfo& m, const ValidationContext& ctx) {
  if (auto r = header(m.header(), ctx.drone + "/camera_optical")) return r;
  if (!image_size_ok(m.width(), m.height())) {
    return "camera size " + std::to_string(m.width()) + "x" + std::to_string(m.height()) + " outside [1, 4096]";
  }
  if (!finite(m.k()) || !finite(m.r()) || !finite(m.p()) || !finite(m.d())) return "calibration not finite";
  if (!(m.k()[0] > 0.0) || !(m.k()[4] > 0.0)) return "focal lengths k[0], k[4] must be > 0";
  if (!(m.k()[2] >= 0.0 && m.k()[2] <= m.width() && m.k()[5] >= 0.0 && m.k()[5] <= m.height())) {
    return "principal point k[2], k[5] outside [0, width] x [0, height]";
  }
  const std::string& model = m.distortion_model();
  std::size_t n = 0;
  if (model.empty()) n = 0;
  else if (model == "plumb_bob") n = 5;
  else if (model == "rational_polynomial") n = 8;
  else if (model == "equidistant") n = 4;
  else return "unknown distortion_model '" + shown(model) + "'";
  if (m.d().size() != n) {
    return "distortion_model '" + model + "' needs " + std::to_string(n) + " coefficients, got " + std::to_string(m.d().size());
  }
  return std::nullopt;
}

Rejection check(const nav_msgs::msg::Odometry& m, const ValidationContext& ctx) {
  if (auto r = header(m.header(), ctx.drone + "/odom")) return r;
  if (m.child_frame_id() != ctx.drone + "/base_link") {
    return "child_frame_id '" + shown(m.child_frame_id()) + "' is not '" + ctx.drone + "/base_link'";
  }
  if (!finite(m.pose().pose().position())) return "position not finite";
  if (auto r = unit_quaternion(m.pose().pose().orientation(), "orientation")) return r;
  if (!finite(m.twist().twist().linear()) || !finite(m.twist().twist().angular())) return "twist not finite";
  if (!finite(m.pose().covariance()) || !finite(m.twist().covariance())) return "covariance not finite";
  return std::nullopt;
}

Rejection check(const geometry_msgs::msg::TwistStamped& m, const ValidationContext&) {
  if (auto r = header(m.header(), "world")) return r;
  if (!finite(m.twist().linear()) || !finite(m.twist().angular())) return "twist not finite";
  return std::nullopt;
}

Rejection check(const orcamesh_msgs::msg::Detections& m, const ValidationContext& ctx) {
  if (auto r = header(m.header(), ctx.drone + "/camera_optical")) return r;
  if (auto r = drone_field(m.drone(), ctx)) return r;
  if (!image_size_ok(m.image_width_px(), m.image_height_px())) {
    return "image size " + std::to_string(m.image_width_px()) + "x" + std::to_string(m.image_height_px()) +
           " outside [1, 4096]";
  }
  if (auto r = bounded(m.detections().size(), wire::kMaxDetections, "detections")) return r;
  if (!wire::image_contrast_ok(m.image_contrast())) return "image_contrast must be in [0, 255]";
  if (m.camera_blind() && !m.detections().empty()) return "camera_blind with detections (a blind frame saw nothing)";
  for (std::size_t i = 0; i < m.detections().size(); ++i) {
    const auto& d = m.detections()[i];
    const std::string at = "detections[" + std::to_string(i) + "]: ";
    if (d.tag_id() < 0) return at + "tag_id negative";
    if (d.hamming() < 0) return at + "hamming negative";
    if (!wire::is_valid_family_name(d.family())) return at + "family '" + shown(d.family()) + "' is not a valid family name";
    if (d.family() != m.detections()[0].family()) return at + "family differs from detections[0]'s";
    if (auto r = other_drone(d.other_drone(), ctx, at)) return r;
    bool ok = finite(d.center().x_px()) && finite(d.center().y_px()) && finite(d.decision_margin());
    for (const auto& c : d.corners()) ok = ok && finite(c.x_px()) && finite(c.y_px());
    if (!ok) return at + "pixel values not finite";
    if (!finite(d.distance_m()) || !(d.distance_m() > 0.0)) return at + "distance_m must be finite and > 0";
  }
  return std::nullopt;
}

Rejection check(const orcamesh_msgs::msg::RelativeStates& m, const ValidationContext& ctx) {
  if (auto r = header(m.header(), "world")) return r;
  if (auto r = drone_field(m.drone(), ctx)) return r;
  if (auto r = bounded(m.states().size(), wire::kMaxStates, "states")) return r;
  if (!wire::blind_cameras_ok(m.blind_cameras())) return "blind_cameras names a camera above bit 7";
  for (std::size_t i = 0; i < m.states().size(); ++i) {
    const auto& s = m.states()[i];
    const std::string at = "states[" + std::to_string(i) + "]: ";
    if (auto r = other_drone(s.other_drone(), ctx, at)) return r;
    if (s.other_tag_id() < -1) return at + "other_tag_id below -1 (unknown)";
    if (!finite(s.p_rel_world()) || !finite(s.v_rel_world())) return at + "p_rel/v_rel not finite";
    if (!finite(s.covariance())) return at + "covariance not finite";
    for (int k = 0; k < 6; ++k) {
      if (s.covariance()[static_cast<std::size_t>(k * 7)] < 0.0) return at + "covariance diagonal negative";
    }
    if (!finite(s.age_s()) || s.age_s() < 0.0) return at + "age_s must be finite and >= 0";
    if (!finite(s.track_duration_s()) || s.track_duration_s() < 0.0) return at + "track_duration_s must be finite and >= 0";
  }
  return std::nullopt;
}

Rejection check(const orcamesh_msgs::msg::AvoidanceStatus& m, const ValidationContext& ctx) {
  if (auto r = header(m.header(), "world")) return r;
  if (auto r = drone_field(m.drone(), ctx)) return r;
  namespace C = orcamesh_msgs::msg::AvoidanceStatus_Constants;
  if (m.mode() != C::MODE_NORMAL && m.mode() != C::MODE_HOVER_FAILSAFE && m.mode() != C::MODE_PASSTHROUGH) {
    return "unknown mode " + std::to_string(m.mode());
  }
  if (m.mode_reason().size() > wire::kMaxModeReason) return "mode_reason longer than 128 characters";
  if (!finite(m.v_pref_world()) || !finite(m.v_cmd_world())) return "velocities not finite";
  if (!finite(m.largest_violation_mps()) || m.largest_violation_mps() < 0.0) return "largest_violation_mps must be finite and >= 0";
  if (auto r = bounded(m.neighbours().size(), wire::kMaxNeighbours, "neighbours")) return r;
  for (std::size_t i = 0; i < m.neighbours().size(); ++i) {
    const auto& c = m.neighbours()[i];
    const std::string at = "neighbours[" + std::to_string(i) + "]: ";
    if (auto r = other_drone(c.other_drone(), ctx, at)) return r;
    if (c.other_tag_id() < -1) return at + "other_tag_id below -1 (unknown)";
    if (!finite(c.u()) || !finite(c.plane_point()) || !finite(c.plane_normal()) || !finite(c.violation_mps())) {
      return at + "not finite";
    }
    const auto& n = c.plane_normal();
    const double len = std::sqrt(n.x() * n.x() + n.y() * n.y() + n.z() * n.z());
    if (std::abs(len - 1.0) > 1e-3) return at + "plane_normal not of unit length";
  }
  return std::nullopt;
}

Rejection check(const orcamesh_msgs::msg::MocapFrame& m, const ValidationContext&) {
  if (auto r = header(m.header(), "world")) return r;
  if (m.source().size() > wire::kMaxSourceName) return "source longer than 32 characters";
  if (auto r = bounded(m.bodies().size(), wire::kMaxMocapBodies, "bodies")) return r;
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < m.bodies().size(); ++i) {
    const auto& b = m.bodies()[i];
    const std::string at = "bodies[" + std::to_string(i) + "]: ";
    if (!wire::is_valid_drone_name(b.name())) return at + "name '" + shown(b.name()) + "' is not a valid drone name";
    if (!names.insert(b.name()).second) return at + "name '" + b.name() + "' repeated";
    if (!finite(b.pose_world_body().position()) || !finite(b.v_world()) || !finite(b.omega_body())) {
      return at + "not finite";
    }
    if (auto r = unit_quaternion(b.pose_world_body().orientation(), at + "orientation")) return r;
  }
  return std::nullopt;
}

Rejection check(const orcamesh_msgs::msg::MeshStats& m, const ValidationContext&) {
  if (!topics::is_valid_namespace(m.drone())) return "drone '" + shown(m.drone()) + "' is not a valid namespace";
  return std::nullopt;
}

}  // namespace orcamesh::mesh
