#include "orcamesh/wire/twist.hpp"

#include <string>

#include "orcamesh/wire/bounds.hpp"
#include "orcamesh/wire/time.hpp"

namespace orcamesh::wire {
namespace {

geometry_msgs::msg::TwistStamped encode(double stamp_s, const geometry::Vec3& v) {
  geometry_msgs::msg::TwistStamped m;
  m.header().stamp(from_seconds(stamp_s));
  m.header().frame_id(std::string(kWorldFrame));
  m.twist().linear().x(v.x());
  m.twist().linear().y(v.y());
  m.twist().linear().z(v.z());
  return m;  // angular: zero (no yaw rate)
}

}  // namespace

geometry_msgs::msg::TwistStamped encode_velocity(const avoidance::VelocitySample& v) {
  return encode(v.stamp_s, v.v_world_mps);
}

Decoded<avoidance::VelocitySample> decode_velocity(const geometry_msgs::msg::TwistStamped& m) {
  const auto stamp = decode_stamp(m.header().stamp());
  if (!stamp) return Decoded<avoidance::VelocitySample>::refused("header.stamp malformed");
  const auto& l = m.twist().linear();
  return Decoded<avoidance::VelocitySample>::ok({*stamp, geometry::Vec3(l.x(), l.y(), l.z())});
}

geometry_msgs::msg::TwistStamped encode_command(const estimation::CommandSample& c) {
  return encode(c.stamp_s, c.v_world_mps);
}

Decoded<estimation::CommandSample> decode_command(const geometry_msgs::msg::TwistStamped& m) {
  const auto v = decode_velocity(m);
  if (!v) return Decoded<estimation::CommandSample>::refused(v.reason());
  return Decoded<estimation::CommandSample>::ok({v->stamp_s, v->v_world_mps});
}

}  // namespace orcamesh::wire
