#include "orcamesh/wire/odometry.hpp"

#include "orcamesh/wire/bounds.hpp"
#include "orcamesh/wire/time.hpp"

namespace orcamesh::wire {
namespace {

geometry::Vec3 vec(const geometry_msgs::msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

void set(geometry_msgs::msg::Vector3& out, const geometry::Vec3& v) {
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
}

}  // namespace

nav_msgs::msg::Odometry encode_odometry(const estimation::OdometrySample& s, std::string_view drone) {
  nav_msgs::msg::Odometry m;
  m.header().stamp(from_seconds(s.stamp_s));
  m.header().frame_id(odom_frame(drone));
  m.child_frame_id(base_frame(drone));
  auto& q = m.pose().pose().orientation();
  q.w(s.q_world_body.w());
  q.x(s.q_world_body.x());
  q.y(s.q_world_body.y());
  q.z(s.q_world_body.z());
  m.pose().covariance().fill(0.0);
  m.pose().covariance()[0] = -1.0;  // no position, no attitude uncertainty: "unknown"
  set(m.twist().twist().linear(), s.q_world_body.normalized().conjugate() * s.v_world_mps);
  m.twist().covariance().fill(0.0);
  m.twist().covariance()[0] = -1.0;
  return m;
}

Decoded<estimation::OdometrySample> decode_odometry(const nav_msgs::msg::Odometry& m) {
  const auto stamp = decode_stamp(m.header().stamp());
  if (!stamp) return Decoded<estimation::OdometrySample>::refused("header.stamp malformed");
  const auto& q = m.pose().pose().orientation();
  return Decoded<estimation::OdometrySample>::ok(estimation::OdometrySample::from_body_velocity(
      *stamp, vec(m.twist().twist().linear()), geometry::Quat(q.w(), q.x(), q.y(), q.z())));
}

Decoded<avoidance::VelocitySample> decode_own_velocity(const nav_msgs::msg::Odometry& m) {
  const auto o = decode_odometry(m);
  if (!o) return Decoded<avoidance::VelocitySample>::refused(o.reason());
  return Decoded<avoidance::VelocitySample>::ok({o->stamp_s, o->v_world_mps});
}

}  // namespace orcamesh::wire
