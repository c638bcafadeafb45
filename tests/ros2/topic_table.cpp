#include "topic_table.hpp"

#include <cmath>
#include <cstdio>

#include "payload_checks.hpp"

namespace orcamesh::ros2_client {
namespace {

template <typename T, std::string (*F)(const T&, const std::string&, const Expect&)>
std::string check_as(const void* sample, const std::string& ns, const Expect& e) {
  return F(*static_cast<const T*>(sample), ns, e);
}
template <typename T>
double stamp_of(const void* sample) {
  const auto& s = static_cast<const T*>(sample)->header.stamp;
  return s.sec + s.nanosec * 1e-9;
}

double seconds(dds_duration_t d) { return d == DDS_INFINITY ? kInfinite : static_cast<double>(d) * 1e-9; }
std::string seconds_text(double s) {
  if (s == kInfinite) return "inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

// What the mesh's writers offer (deploy/qos/orcamesh_qos.xml): sensor, control, status.
constexpr QosView kSensor{false, false, 0.1, true, 0.5};
constexpr QosView kControl{true, false, 0.1, true, 0.5};
constexpr QosView kStatus{true, true, kInfinite, false, kInfinite};
// The avoidance's outputs (TopicSpec::max_stamp_regression_s).
constexpr double kDecisionRegression_s = 1.0;

}  // namespace

bool same(const QosView& a, const QosView& b) {
  auto same_s = [](double x, double y) { return x == y || std::abs(x - y) < 1e-9; };
  return a.reliable == b.reliable && a.transient_local == b.transient_local && a.manual_by_topic == b.manual_by_topic &&
         same_s(a.deadline_s, b.deadline_s) && same_s(a.lease_s, b.lease_s);
}

std::string to_string(const QosView& q) {
  return std::string(q.reliable ? "reliable" : "best_effort") + "/" + (q.transient_local ? "transient_local" : "volatile") +
         "/deadline " + seconds_text(q.deadline_s) + "/" + (q.manual_by_topic ? "manual_by_topic" : "automatic") +
         " lease " + seconds_text(q.lease_s);
}

QosView qos_view(const dds_qos_t* qos) {
  QosView v;
  dds_reliability_kind_t rel = DDS_RELIABILITY_RELIABLE;
  dds_duration_t blocking = 0;
  if (dds_qget_reliability(qos, &rel, &blocking)) v.reliable = rel == DDS_RELIABILITY_RELIABLE;
  dds_durability_kind_t dur = DDS_DURABILITY_VOLATILE;
  if (dds_qget_durability(qos, &dur)) v.transient_local = dur == DDS_DURABILITY_TRANSIENT_LOCAL;
  dds_duration_t deadline = DDS_INFINITY;
  if (dds_qget_deadline(qos, &deadline)) v.deadline_s = seconds(deadline);
  dds_liveliness_kind_t live = DDS_LIVELINESS_AUTOMATIC;
  dds_duration_t lease = DDS_INFINITY;
  if (dds_qget_liveliness(qos, &live, &lease)) {
    v.manual_by_topic = live == DDS_LIVELINESS_MANUAL_BY_TOPIC;
    v.lease_s = seconds(lease);
  }
  return v;
}

std::string_view to_string(Ros2Profile p) {
  switch (p) {
    case Ros2Profile::sensor_data: return "SensorDataQoS";
    case Ros2Profile::default_qos: return "QoS(10)";
    case Ros2Profile::latched: return "QoS(1).transient_local()";
  }
  return "?";
}

dds_qos_t* make_qos(Ros2Profile p) {
  dds_qos_t* q = dds_create_qos();
  switch (p) {
    case Ros2Profile::sensor_data:
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 5);
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      break;
    case Ros2Profile::default_qos:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 10);
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      break;
    case Ros2Profile::latched:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
  }
  return q;
}

const std::vector<TopicSpec>& topic_table() {
  static const std::vector<TopicSpec> table{
      {"camera/image", Scope::drone, "sensor_msgs::msg::dds_::Image_", &sensor_msgs_msg_dds__Image__desc, kSensor,
       Ros2Profile::sensor_data, check_as<sensor_msgs_msg_dds__Image_, check_image>,
       stamp_of<sensor_msgs_msg_dds__Image_>},
      {"camera/camera_info", Scope::drone, "sensor_msgs::msg::dds_::CameraInfo_",
       &sensor_msgs_msg_dds__CameraInfo__desc, kStatus, Ros2Profile::latched,
       check_as<sensor_msgs_msg_dds__CameraInfo_, check_camera_info>, stamp_of<sensor_msgs_msg_dds__CameraInfo_>},
      {"odometry", Scope::drone, "nav_msgs::msg::dds_::Odometry_", &nav_msgs_msg_dds__Odometry__desc, kSensor,
       Ros2Profile::sensor_data, check_as<nav_msgs_msg_dds__Odometry_, check_odometry>,
       stamp_of<nav_msgs_msg_dds__Odometry_>},
      {"detections", Scope::drone, "orcamesh_msgs::msg::dds_::Detections_", &orcamesh_msgs_msg_dds__Detections__desc,
       kControl, Ros2Profile::default_qos, check_as<orcamesh_msgs_msg_dds__Detections_, check_detections>,
       stamp_of<orcamesh_msgs_msg_dds__Detections_>},
      {"relative_states", Scope::drone, "orcamesh_msgs::msg::dds_::RelativeStates_",
       &orcamesh_msgs_msg_dds__RelativeStates__desc, kControl, Ros2Profile::default_qos,
       check_as<orcamesh_msgs_msg_dds__RelativeStates_, check_relative_states>,
       stamp_of<orcamesh_msgs_msg_dds__RelativeStates_>},
      {"preferred_velocity", Scope::drone, "geometry_msgs::msg::dds_::TwistStamped_",
       &geometry_msgs_msg_dds__TwistStamped__desc, kControl, Ros2Profile::default_qos,
       check_as<geometry_msgs_msg_dds__TwistStamped_, check_velocity>, stamp_of<geometry_msgs_msg_dds__TwistStamped_>},
      {"cmd_velocity", Scope::drone, "geometry_msgs::msg::dds_::TwistStamped_",
       &geometry_msgs_msg_dds__TwistStamped__desc, kControl, Ros2Profile::default_qos,
       check_as<geometry_msgs_msg_dds__TwistStamped_, check_velocity>, stamp_of<geometry_msgs_msg_dds__TwistStamped_>,
       kDecisionRegression_s},
      {"avoidance/status", Scope::drone, "orcamesh_msgs::msg::dds_::AvoidanceStatus_",
       &orcamesh_msgs_msg_dds__AvoidanceStatus__desc, kStatus, Ros2Profile::latched,
       check_as<orcamesh_msgs_msg_dds__AvoidanceStatus_, check_avoidance_status>,
       stamp_of<orcamesh_msgs_msg_dds__AvoidanceStatus_>, kDecisionRegression_s},
      {"mesh/stats", Scope::any, "orcamesh_msgs::msg::dds_::MeshStats_", &orcamesh_msgs_msg_dds__MeshStats__desc,
       kStatus, Ros2Profile::latched, check_as<orcamesh_msgs_msg_dds__MeshStats_, check_mesh_stats>,
       stamp_of<orcamesh_msgs_msg_dds__MeshStats_>},
      {"mocap", Scope::world, "orcamesh_msgs::msg::dds_::MocapFrame_", &orcamesh_msgs_msg_dds__MocapFrame__desc,
       kControl, Ros2Profile::default_qos, check_as<orcamesh_msgs_msg_dds__MocapFrame_, check_mocap>,
       stamp_of<orcamesh_msgs_msg_dds__MocapFrame_>},
  };
  return table;
}

const TopicSpec* find_spec(std::string_view dds_topic, std::string& ns) {
  if (dds_topic.substr(0, 3) != "rt/") return nullptr;
  const auto rest = dds_topic.substr(3);
  const auto slash = rest.find('/');
  if (slash == std::string_view::npos || slash == 0) return nullptr;
  const auto n = rest.substr(0, slash);
  const auto relative = rest.substr(slash + 1);
  const bool world = n == "world";
  for (const auto& spec : topic_table()) {
    if (spec.relative != relative) continue;
    if ((spec.scope == Scope::world && !world) || (spec.scope == Scope::drone && world)) continue;
    ns = std::string(n);
    return &spec;
  }
  return nullptr;
}

std::vector<std::string> expected_topics(const std::vector<std::string>& drones) {
  std::vector<std::string> out;
  for (const auto& d : drones) {
    for (const auto& spec : topic_table()) {
      if (spec.scope != Scope::world) out.push_back("rt/" + d + "/" + std::string(spec.relative));
    }
  }
  for (const auto& spec : topic_table()) {
    if (spec.scope != Scope::drone) out.push_back("rt/world/" + std::string(spec.relative));
  }
  return out;
}

}  // namespace orcamesh::ros2_client
