#include "orcamesh/groundtruth_logger/rows.hpp"

#include "orcamesh/groundtruth_logger/recording.hpp"
#include "orcamesh/mesh/time.hpp"
#include "orcamesh/wire/twist.hpp"

namespace orcamesh::groundtruth_logger {

namespace logdb = scoring::logdb;
using geometry::Quat;
using geometry::Vec3;

namespace {
Vec3 vec(const geometry_msgs::msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 vec(const geometry_msgs::msg::Point& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

void push_rows(logdb::LogWriter& log, const orcamesh_msgs::msg::MocapFrame& f) {
  const double t = mesh::to_seconds(f.header().stamp());
  for (const auto& b : f.bodies()) {
    const auto& q = b.pose_world_body().orientation();
    log.push(logdb::MocapRow{t, b.name(), vec(b.pose_world_body().position()), vec(b.v_world()),
                             Quat(q.w(), q.x(), q.y(), q.z())});
  }
}

void push_rows(logdb::LogWriter& log, const std::string& d, const orcamesh_msgs::msg::Detections& m,
               const std::map<int, std::string>& tags) {
  const double t = mesh::to_seconds(m.header().stamp());
  for (const auto& x : m.detections()) {
    // The detector names the drone (other_drone); older writers left it empty: then the map.
    log.push(logdb::DetectionRow{t, d, detection_target(x.other_drone(), x.tag_id(), tags), x.tag_id(),
                                 x.center().x_px(), x.center().y_px(), x.distance_m(), x.decision_margin()});
  }
}

void push_rows(logdb::LogWriter& log, const std::string& d, const orcamesh_msgs::msg::RelativeStates& m) {
  const double t = mesh::to_seconds(m.header().stamp());
  for (const auto& s : m.states()) {
    log.push(logdb::RelativeStateRow{t, d, s.other_drone(), vec(s.p_rel_world()), vec(s.v_rel_world()), s.tracked(),
                                     s.age_s()});
  }
}

wire::Rejection command_refusal(const geometry_msgs::msg::TwistStamped& m) {
  const auto yaw_rate = wire::decode_yaw_rate(m);
  if (!yaw_rate) return yaw_rate.reason();
  return std::nullopt;
}

bool push_rows(logdb::LogWriter& log, const std::string& d, logdb::VelocityRow::Kind kind,
               const geometry_msgs::msg::TwistStamped& m) {
  double yaw_rate_radps = 0.0;
  if (kind == logdb::VelocityRow::Kind::Command) {
    const auto yaw_rate = wire::decode_yaw_rate(m);
    if (!yaw_rate) return false;
    yaw_rate_radps = *yaw_rate;
  }
  log.push(logdb::VelocityRow{mesh::to_seconds(m.header().stamp()), d, kind, vec(m.twist().linear()), yaw_rate_radps});
  return true;
}

void push_rows(logdb::LogWriter& log, const std::string& d, const orcamesh_msgs::msg::AvoidanceStatus& s) {
  const double t = mesh::to_seconds(s.header().stamp());
  const Vec3 pref = vec(s.v_pref_world());
  log.push(logdb::AvoidanceRow{t, d, s.mode(), s.mode_reason(), pref, vec(s.v_cmd_world()), s.feasible(),
                               s.largest_violation_mps()});
  for (const auto& n : s.neighbours()) {
    log.push(logdb::correction_row(t, d, n.other_drone(), vec(n.u()), vec(n.plane_point()), vec(n.plane_normal()),
                                   n.active(), pref));
  }
}

}  // namespace orcamesh::groundtruth_logger
