#include "orcamesh/wire/twist.hpp"

#include <cmath>
#include <string>

#include "orcamesh/avoidance/gaze.hpp"
#include "orcamesh/wire/bounds.hpp"
#include "orcamesh/wire/time.hpp"

namespace orcamesh::wire {
namespace {

geometry_msgs::msg::TwistStamped encode(double stamp_s, const geometry::Vec3& v, double yaw_rate_radps = 0.0) {
  geometry_msgs::msg::TwistStamped m;
  m.header().stamp(from_seconds(stamp_s));
  m.header().frame_id(std::string(kWorldFrame));
  m.twist().linear().x(v.x());
  m.twist().linear().y(v.y());
  m.twist().linear().z(v.z());
  m.twist().angular().z(yaw_rate_radps);
  return m;
}

}  // namespace

geometry_msgs::msg::TwistStamped encode_velocity(const avoidance::VelocitySample& v, double yaw_rate_radps) {
  return encode(v.stamp_s, v.v_world_mps, yaw_rate_radps);
}

Decoded<double> decode_yaw_rate(const geometry_msgs::msg::TwistStamped& m) {
  if (!decode_stamp(m.header().stamp())) return Decoded<double>::refused("header.stamp malformed");
  const auto& a = m.twist().angular();
  if (a.x() != 0.0 || a.y() != 0.0) return Decoded<double>::refused("angular.x/y must be 0 (a yaw rate only)");
  if (!std::isfinite(a.z())) return Decoded<double>::refused("angular.z not finite");
  if (std::abs(a.z()) > avoidance::kMaxYawRateCommand_radps) {
    return Decoded<double>::refused("angular.z beyond the largest yaw-rate command (avoidance::kMaxYawRateCommand_radps)");
  }
  return Decoded<double>::ok(a.z());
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
