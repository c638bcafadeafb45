#include "orcamesh/wire/world.hpp"

#include <set>
#include <stdexcept>

#include "orcamesh/vision/camera.hpp"
#include "orcamesh/wire/bounds.hpp"
#include "orcamesh/wire/camera_info.hpp"
#include "orcamesh/wire/time.hpp"

namespace orcamesh::wire {
namespace {

void set(geometry_msgs::msg::Vector3& out, const world::Vec3& v) {
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
}

void set_pose(geometry_msgs::msg::Pose& out, const world::Vec3& p, const world::Quat& q) {
  out.position().x(p.x());
  out.position().y(p.y());
  out.position().z(p.z());
  out.orientation().w(q.w());
  out.orientation().x(q.x());
  out.orientation().y(q.y());
  out.orientation().z(q.z());
}

world::Vec3 vec(const geometry_msgs::msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }
world::Vec3 vec(const geometry_msgs::msg::Point& v) { return {v.x(), v.y(), v.z()}; }

// The first name that is invalid or repeated, or nullopt.
template <class Names>
Rejection names_ok(const Names& names) {
  std::set<std::string_view> seen;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string_view n = names[i];
    if (!is_valid_drone_name(n)) return "bodies[" + std::to_string(i) + "]: name is not a valid drone name";
    if (!seen.insert(n).second) return "bodies[" + std::to_string(i) + "]: name '" + std::string(n) + "' repeated";
  }
  return std::nullopt;
}

}  // namespace

nav_msgs::msg::Odometry encode_odometry(const world::OdometrySample& o, std::string_view drone, double stamp_s,
                                        const world::OdometryParams& p, const world::Vec3& omega_body) {
  nav_msgs::msg::Odometry m;
  m.header().stamp(from_seconds(stamp_s));
  m.header().frame_id(odom_frame(drone));
  m.child_frame_id(base_frame(drone));
  set_pose(m.pose().pose(), o.p_odom_m, o.q_world_body_est);
  m.pose().covariance().fill(0.0);
  m.pose().covariance()[0] = -1.0;  // dead-reckoned position: unknown, drifts
  set(m.twist().twist().linear(), o.v_body_mps);
  set(m.twist().twist().angular(), omega_body);
  auto& c = m.twist().covariance();
  c.fill(0.0);
  const double sv = p.velocity_noise_mps * p.velocity_noise_mps + p.velocity_bias_sigma_mps * p.velocity_bias_sigma_mps;
  c[0] = sv;
  c[7] = sv;
  c[14] = p.vertical_noise_mps * p.vertical_noise_mps;
  c[21] = c[28] = c[35] = 1e-4;
  return m;
}

sensor_msgs::msg::CameraInfo encode_camera_info(const world::CameraIntrinsics& k, double stamp_s,
                                                std::string_view drone) {
  vision::CameraModel c;
  c.width_px = k.width_px;
  c.height_px = k.height_px;
  c.fx_px = k.fx_px;
  c.fy_px = k.fy_px;
  c.cx_px = k.cx_px;
  c.cy_px = k.cy_px;
  return encode_camera_info(c, stamp_s, drone);
}

orcamesh_msgs::msg::MocapFrame encode_mocap(const world::MocapFrame& f, const std::vector<std::string>& names,
                                            std::string_view source, double epoch_s) {
  if (names.size() != f.bodies.size()) throw std::invalid_argument("encode_mocap: one name per body needed");
  if (f.bodies.size() > kMaxMocapBodies) throw std::invalid_argument("encode_mocap: more than kMaxMocapBodies bodies");
  if (source.size() > kMaxSourceName) throw std::invalid_argument("encode_mocap: source longer than kMaxSourceName");
  if (auto r = names_ok(names)) throw std::invalid_argument("encode_mocap: " + *r);
  orcamesh_msgs::msg::MocapFrame m;
  m.header().stamp(from_seconds(epoch_s + f.stamp_s));
  m.header().frame_id(std::string(kWorldFrame));
  m.source(std::string(source));
  m.bodies().resize(f.bodies.size());
  for (std::size_t i = 0; i < f.bodies.size(); ++i) {
    auto& b = m.bodies()[i];
    b.name(names[i]);
    set_pose(b.pose_world_body(), f.bodies[i].p_world_m, f.bodies[i].q_world_body);
    set(b.v_world(), f.bodies[i].v_world_mps);
    set(b.omega_body(), f.bodies[i].omega_body_radps);
  }
  return m;
}

Decoded<MocapSample> decode_mocap(const orcamesh_msgs::msg::MocapFrame& m) {
  using D = Decoded<MocapSample>;
  const auto stamp = decode_stamp(m.header().stamp());
  if (!stamp) return D::refused("header.stamp malformed");
  if (m.bodies().size() > kMaxMocapBodies) {
    return D::refused(std::to_string(m.bodies().size()) + " bodies, more than " + std::to_string(kMaxMocapBodies));
  }
  MocapSample out;
  out.source = m.source();
  out.frame.stamp_s = *stamp;
  out.names.reserve(m.bodies().size());
  out.frame.bodies.reserve(m.bodies().size());
  for (const auto& b : m.bodies()) {
    out.names.push_back(b.name());
    world::MocapFrame::Body body;
    body.p_world_m = vec(b.pose_world_body().position());
    const auto& q = b.pose_world_body().orientation();
    body.q_world_body = world::Quat(q.w(), q.x(), q.y(), q.z());
    body.v_world_mps = vec(b.v_world());
    body.omega_body_radps = vec(b.omega_body());
    out.frame.bodies.push_back(body);
  }
  if (auto r = names_ok(out.names)) return D::refused(*r);
  return D::ok(std::move(out));
}

}  // namespace orcamesh::wire
