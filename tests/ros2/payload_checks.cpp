#include "payload_checks.hpp"

#include <cmath>
#include <cstring>
#include <initializer_list>
#include <string_view>

namespace orcamesh::ros2_client {
namespace {

bool finite(std::initializer_list<double> xs) {
  for (double x : xs) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}
bool finite(const geometry_msgs_msg_dds__Vector3_& v) { return finite({v.x, v.y, v.z}); }
double norm(const geometry_msgs_msg_dds__Vector3_& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }
bool all_finite(const double* xs, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(xs[i])) return false;
  }
  return true;
}
std::string_view text(const char* s) { return s == nullptr ? std::string_view() : std::string_view(s); }
std::string num(double x) { return std::to_string(x); }

// A unit quaternion (w, x, y, z) within 1e-6.
std::string check_quaternion(const geometry_msgs_msg_dds__Quaternion_& q, std::string_view what) {
  if (!finite({q.x, q.y, q.z, q.w})) return std::string(what) + " not finite";
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (std::abs(n - 1.0) > 1e-6) return std::string(what) + " norm " + num(n) + ", not 1";
  return "";
}

// A stamp on the mesh's (wall) clock; a frame for spatial data (mesh stats have none).
std::string check_header(const std_msgs_msg_dds__Header_& h, bool spatial = true) {
  if (h.stamp.nanosec >= 1000000000u) return "header.stamp.nanosec >= 1e9";
  if (h.stamp.sec <= 0) return "header.stamp not on the wall clock (sec <= 0)";
  if (spatial && text(h.frame_id).empty()) return "header.frame_id empty";
  return "";
}

std::string check_own_drone(const char* drone, const std::string& ns) {
  if (text(drone) != ns) return "drone '" + std::string(text(drone)) + "' on the topics of " + ns;
  return "";
}

int bytes_per_pixel(std::string_view encoding) {
  if (encoding == "mono8") return 1;
  if (encoding == "rgb8" || encoding == "bgr8") return 3;
  return 0;
}

}  // namespace

std::string check_image(const sensor_msgs_msg_dds__Image_& m, const std::string&, const Expect& e) {
  if (auto h = check_header(m.header); !h.empty()) return h;
  if (m.width != e.image_width_px || m.height != e.image_height_px) {
    return "image " + std::to_string(m.width) + "x" + std::to_string(m.height) + ", the scenario's camera is " +
           std::to_string(e.image_width_px) + "x" + std::to_string(e.image_height_px);
  }
  const int bpp = bytes_per_pixel(text(m.encoding));
  if (bpp == 0) return "encoding '" + std::string(text(m.encoding)) + "' is not mono8, rgb8 or bgr8";
  if (m.is_bigendian != 0) return "is_bigendian " + std::to_string(m.is_bigendian) + " for 8-bit pixels";
  if (m.step != m.width * static_cast<std::uint32_t>(bpp)) return "step " + std::to_string(m.step) + " != width * bytes per pixel";
  if (m.data._length != static_cast<std::uint64_t>(m.step) * m.height) {
    return "data length " + std::to_string(m.data._length) + " != step * height";
  }
  return "";
}

std::string check_camera_info(const sensor_msgs_msg_dds__CameraInfo_& m, const std::string&, const Expect& e) {
  if (auto h = check_header(m.header); !h.empty()) return h;
  if (m.width != e.image_width_px || m.height != e.image_height_px) return "camera_info size differs from the scenario's camera";
  if (!all_finite(m.k, 9) || !all_finite(m.r, 9) || !all_finite(m.p, 12)) return "k, r or p not finite";
  // Pinhole with the scenario's horizontal field of view: fx = (width / 2) / tan(hfov / 2).
  const double fx = (e.image_width_px / 2.0) / std::tan(e.hfov_deg * M_PI / 360.0);
  if (std::abs(m.k[0] - fx) > 0.02 * fx) return "k[0] (fx) " + num(m.k[0]) + ", the scenario's hfov gives " + num(fx);
  if (!(m.k[4] > 0) || m.k[8] != 1.0) return "k is not a camera matrix (fy <= 0 or k[8] != 1)";
  if (std::abs(m.k[2] - e.image_width_px / 2.0) > 1.0 || std::abs(m.k[5] - e.image_height_px / 2.0) > 1.0) {
    return "principal point (" + num(m.k[2]) + ", " + num(m.k[5]) + ") not at the image centre";
  }
  if (m.p[0] != m.k[0] || m.p[10] != 1.0) return "p does not carry k (p[0] != fx or p[10] != 1)";
  return "";
}

std::string check_odometry(const nav_msgs_msg_dds__Odometry_& m, const std::string&, const Expect& e) {
  if (auto h = check_header(m.header); !h.empty()) return h;
  if (text(m.child_frame_id).empty()) return "child_frame_id empty";
  const auto& p = m.pose.pose.position;
  if (!finite({p.x, p.y, p.z})) return "pose.position not finite";
  if (auto q = check_quaternion(m.pose.pose.orientation, "pose.orientation"); !q.empty()) return q;
  if (!finite(m.twist.twist.linear) || !finite(m.twist.twist.angular)) return "twist not finite";
  // On-board velocity estimate: the vehicle's speed plus the odometry's noise and bias.
  if (norm(m.twist.twist.linear) > e.max_speed_mps + 0.5) return "twist speed " + num(norm(m.twist.twist.linear)) + " m/s";
  if (!all_finite(m.pose.covariance, 36) || !all_finite(m.twist.covariance, 36)) return "covariance not finite";
  return "";
}

std::string check_velocity(const geometry_msgs_msg_dds__TwistStamped_& m, const std::string&, const Expect& e) {
  if (auto h = check_header(m.header); !h.empty()) return h;
  if (text(m.header.frame_id) != "world") return "frame_id '" + std::string(text(m.header.frame_id)) + "', not world";
  if (!finite(m.twist.linear) || !finite(m.twist.angular)) return "twist not finite";
  if (norm(m.twist.linear) > e.max_speed_mps + 1e-9) {
    return "speed " + num(norm(m.twist.linear)) + " m/s above the vehicle's " + num(e.max_speed_mps);
  }
  return "";
}

std::string check_detections(const orcamesh_msgs_msg_dds__Detections_& m, const std::string& ns, const Expect& e) {
  if (auto h = check_header(m.header); !h.empty()) return h;
  if (auto d = check_own_drone(m.drone, ns); !d.empty()) return d;
  if (m.image_width_px != e.image_width_px || m.image_height_px != e.image_height_px) return "image size differs from the camera";
  if (m.camera != 0) return "camera " + std::to_string(m.camera) + " (the flight's drones carry the forward camera alone)";
  if (!(m.image_contrast >= 0.0F && m.image_contrast <= 255.0F)) return "image_contrast " + num(m.image_contrast);
  if (m.camera_blind && m.detections._length > 0) return "a camera judged blind in a frame with detections";
  for (std::uint32_t i = 0; i < m.detections._length; ++i) {
    const auto& t = m.detections._buffer[i];
    if (t.tag_id < 0) return "tag_id < 0";
    if (text(t.family).empty()) return "detection without a tag family";
    if (!(t.distance_m > 0) || !std::isfinite(t.distance_m)) return "distance_m " + num(t.distance_m);
    if (!(t.center.x_px >= 0 && t.center.x_px <= m.image_width_px && t.center.y_px >= 0 &&
          t.center.y_px <= m.image_height_px)) {
      return "tag centre outside the image";
    }
  }
  return "";
}

std::string check_relative_states(const orcamesh_msgs_msg_dds__RelativeStates_& m, const std::string& ns,
                                  const Expect&) {
  if (auto h = check_header(m.header); !h.empty()) return h;
  if (auto d = check_own_drone(m.drone, ns); !d.empty()) return d;
  if (m.blind_cameras != 0) return "blind cameras " + std::to_string(m.blind_cameras) + " (the flight's camera is lit)";
  for (std::uint32_t i = 0; i < m.states._length; ++i) {
    const auto& s = m.states._buffer[i];
    if (!finite(s.p_rel_world) || !finite(s.v_rel_world) || !all_finite(s.covariance, 36)) return "state not finite";
    for (int k = 0; k < 6; ++k) {
      if (s.covariance[k * 7] < 0) return "negative variance";
    }
    if (!(s.age_s >= 0) || !(s.track_duration_s >= 0)) return "negative age or track duration";
    if (text(s.other_drone) == ns) return "a relative state of the drone itself";
  }
  return "";
}

std::string check_avoidance_status(const orcamesh_msgs_msg_dds__AvoidanceStatus_& m, const std::string& ns,
                                   const Expect& e) {
  if (auto h = check_header(m.header); !h.empty()) return h;
  if (auto d = check_own_drone(m.drone, ns); !d.empty()) return d;
  if (m.mode > 2) return "mode " + std::to_string(m.mode) + " (MODE_NORMAL, HOVER_FAILSAFE or PASSTHROUGH expected)";
  if (text(m.mode_reason).empty()) return "mode_reason empty";
  if (!finite(m.v_pref_world) || !finite(m.v_cmd_world)) return "velocities not finite";
  if (norm(m.v_cmd_world) > e.max_speed_mps + 1e-9) return "v_cmd_world above the vehicle's speed";
  if (m.mode == 1 && norm(m.v_cmd_world) != 0.0) return "hover failsafe with a non-zero command";
  for (std::uint32_t i = 0; i < m.neighbours._length; ++i) {
    const auto& c = m.neighbours._buffer[i];
    if (!finite(c.u) || !finite(c.plane_point) || !finite(c.plane_normal)) return "neighbour constraint not finite";
    if (std::abs(norm(c.plane_normal) - 1.0) > 1e-6) return "plane_normal not a unit vector";
  }
  return "";
}

std::string check_mocap(const orcamesh_msgs_msg_dds__MocapFrame_& m, const std::string&, const Expect& e) {
  if (auto h = check_header(m.header); !h.empty()) return h;
  if (text(m.source).empty()) return "source empty";
  for (const auto& drone : e.drones) {
    bool seen = false;
    for (std::uint32_t i = 0; i < m.bodies._length; ++i) seen = seen || text(m.bodies._buffer[i].name) == drone;
    if (!seen) return "no body " + drone;
  }
  for (std::uint32_t i = 0; i < m.bodies._length; ++i) {
    const auto& b = m.bodies._buffer[i];
    const auto& p = b.pose_world_body.position;
    if (!finite({p.x, p.y, p.z}) || !finite(b.v_world) || !finite(b.omega_body)) return "body not finite";
    if (auto q = check_quaternion(b.pose_world_body.orientation, "orientation"); !q.empty()) return q;
    if (norm(b.v_world) > e.max_speed_mps + 0.5) return "body speed " + num(norm(b.v_world)) + " m/s";
  }
  return "";
}

std::string check_mesh_stats(const orcamesh_msgs_msg_dds__MeshStats_& m, const std::string& ns, const Expect&) {
  if (auto h = check_header(m.header, false); !h.empty()) return h;
  if (auto d = check_own_drone(m.drone, ns); !d.empty()) return d;
  if (text(m.participant).rfind(ns + "/", 0) != 0) return "participant '" + std::string(text(m.participant)) + "' not in " + ns;
  for (std::uint32_t i = 0; i < m.endpoints._length; ++i) {
    if (text(m.endpoints._buffer[i].topic).rfind("rt/", 0) != 0) return "endpoint topic outside rt/";
  }
  return "";
}

}  // namespace orcamesh::ros2_client
