#include "orcamesh/mesh/validate.hpp"

#include <cmath>
#include <string>

#include "orcamesh/mesh/topics.hpp"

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

Rejection header(const std_msgs::msg::Header& h, const std::string& expected_frame) {
  if (h.stamp().sec() < 0) return "header.stamp.sec negative";
  if (h.stamp().nanosec() >= 1000000000u) return "header.stamp.nanosec >= 1e9";
  if (h.frame_id() != expected_frame) {
    return "header.frame_id '" + h.frame_id() + "' is not the expected '" + expected_frame + "'";
  }
  return std::nullopt;
}

Rejection drone_field(const std::string& drone, const ValidationContext& ctx) {
  if (drone != ctx.drone) return "drone '" + drone + "' is not the topic's namespace '" + ctx.drone + "'";
  return std::nullopt;
}

int bytes_per_pixel(const std::string& encoding) {
  if (encoding == "mono8") return 1;
  if (encoding == "mono16") return 2;
  if (encoding == "rgb8" || encoding == "bgr8") return 3;
  if (encoding == "rgba8" || encoding == "bgra8") return 4;
  return 0;
}

}  // namespace

Rejection check(const sensor_msgs::msg::Image& m, const ValidationContext& ctx) {
  if (auto r = header(m.header(), ctx.drone + "/camera_optical")) return r;
  if (m.width() < 1 || m.width() > 16384 || m.height() < 1 || m.height() > 16384) {
    return "image size " + std::to_string(m.width()) + "x" + std::to_string(m.height()) + " outside [1, 16384]";
  }
  const int bpp = bytes_per_pixel(m.encoding());
  if (bpp == 0) return "unknown encoding '" + m.encoding() + "'";
  if (m.is_bigendian() > 1) return "is_bigendian not 0 or 1";
  if (static_cast<std::uint64_t>(m.step()) < static_cast<std::uint64_t>(m.width()) * static_cast<std::uint64_t>(bpp)) {
    return "step " + std::to_string(m.step()) + " < width * bytes per pixel";
  }
  const std::uint64_t expected = static_cast<std::uint64_t>(m.step()) * m.height();
  if (m.data().size() != expected) {
    return "data size " + std::to_string(m.data().size()) + " != step * height = " + std::to_string(expected);
  }
  return std::nullopt;
}

Rejection check(const sensor_msgs::msg::CameraInfo& m, const ValidationContext& ctx) {
  if (auto r = header(m.header(), ctx.drone + "/camera_optical")) return r;
  if (m.width() < 1 || m.height() < 1) return "camera size is zero";
  if (!finite(m.k()) || !finite(m.r()) || !finite(m.p()) || !finite(m.d())) return "calibration not finite";
  if (!(m.k()[0] > 0.0) || !(m.k()[4] > 0.0)) return "focal lengths k[0], k[4] must be > 0";
  const std::string& model = m.distortion_model();
  std::size_t n = 0;
  if (model.empty()) n = 0;
  else if (model == "plumb_bob") n = 5;
  else if (model == "rational_polynomial") n = 8;
  else if (model == "equidistant") n = 4;
  else return "unknown distortion_model '" + model + "'";
  if (m.d().size() != n) {
    return "distortion_model '" + model + "' needs " + std::to_string(n) + " coefficients, got " + std::to_string(m.d().size());
  }
  return std::nullopt;
}

Rejection check(const nav_msgs::msg::Odometry& m, const ValidationContext& ctx) {
  if (auto r = header(m.header(), ctx.drone + "/odom")) return r;
  if (m.child_frame_id() != ctx.drone + "/base_link") {
    return "child_frame_id '" + m.child_frame_id() + "' is not '" + ctx.drone + "/base_link'";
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
  for (std::size_t i = 0; i < m.detections().size(); ++i) {
    const auto& d = m.detections()[i];
    const std::string at = "detections[" + std::to_string(i) + "]: ";
    if (d.tag_id() < 0) return at + "tag_id negative";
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
  for (std::size_t i = 0; i < m.states().size(); ++i) {
    const auto& s = m.states()[i];
    const std::string at = "states[" + std::to_string(i) + "]: ";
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
  if (!finite(m.v_pref_world()) || !finite(m.v_cmd_world())) return "velocities not finite";
  if (!finite(m.largest_violation_mps()) || m.largest_violation_mps() < 0.0) return "largest_violation_mps must be finite and >= 0";
  for (std::size_t i = 0; i < m.neighbours().size(); ++i) {
    const auto& c = m.neighbours()[i];
    const std::string at = "neighbours[" + std::to_string(i) + "]: ";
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
  for (std::size_t i = 0; i < m.bodies().size(); ++i) {
    const auto& b = m.bodies()[i];
    const std::string at = "bodies[" + std::to_string(i) + "]: ";
    if (!topics::is_valid_namespace(b.name())) return at + "name '" + b.name() + "' is not a valid drone name";
    if (!finite(b.pose_world_body().position()) || !finite(b.v_world()) || !finite(b.omega_body())) {
      return at + "not finite";
    }
    if (auto r = unit_quaternion(b.pose_world_body().orientation(), at + "orientation")) return r;
  }
  return std::nullopt;
}

Rejection check(const orcamesh_msgs::msg::MeshStats& m, const ValidationContext&) {
  if (!topics::is_valid_namespace(m.drone())) return "drone '" + m.drone() + "' is not a valid namespace";
  return std::nullopt;
}

}  // namespace orcamesh::mesh
