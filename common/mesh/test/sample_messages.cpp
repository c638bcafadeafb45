#include "sample_messages.hpp"

#include <cmath>

namespace orcamesh::mesh::testing {
namespace {
std_msgs::msg::Header header(std::int32_t seq, const std::string& frame) {
  std_msgs::msg::Header h;
  builtin_interfaces::msg::Time t;
  t.sec(seq);
  t.nanosec(500000000u);
  h.stamp(t);
  h.frame_id(frame);
  return h;
}
// The other drone a sample names: never the observer itself (the validator refuses that).
std::string other_than(const std::string& drone) { return drone == "drone2" ? "drone3" : "drone2"; }
geometry_msgs::msg::Vector3 vec(double x, double y, double z) {
  geometry_msgs::msg::Vector3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}
geometry_msgs::msg::Quaternion yaw_quaternion(double yaw) {
  geometry_msgs::msg::Quaternion q;
  q.w(std::cos(yaw / 2));
  q.x(0);
  q.y(0);
  q.z(std::sin(yaw / 2));
  return q;
}
}  // namespace

sensor_msgs::msg::Image image(const std::string& drone, std::int32_t seq, std::uint32_t width, std::uint32_t height) {
  sensor_msgs::msg::Image m;
  m.header(header(seq, drone + "/camera_optical"));
  m.width(width);
  m.height(height);
  m.encoding("mono8");
  m.is_bigendian(0);
  m.step(width);
  m.data().resize(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < m.data().size(); ++i) m.data()[i] = static_cast<std::uint8_t>((i + static_cast<std::size_t>(seq)) & 0xff);
  return m;
}

sensor_msgs::msg::CameraInfo camera_info(const std::string& drone, std::int32_t seq) {
  sensor_msgs::msg::CameraInfo m;
  m.header(header(seq, drone + "/camera_optical"));
  m.width(640);
  m.height(360);
  m.distortion_model("plumb_bob");
  m.d({0.01, -0.002, 0.0, 0.0, 0.0});
  const double f = 320.0 / std::tan(46.0 * M_PI / 180.0);
  m.k({f, 0, 319.5, 0, f, 179.5, 0, 0, 1});
  m.r({1, 0, 0, 0, 1, 0, 0, 0, 1});
  m.p({f, 0, 319.5, 0, 0, f, 179.5, 0, 0, 0, 1, 0});
  return m;
}

nav_msgs::msg::Odometry odometry(const std::string& drone, std::int32_t seq) {
  nav_msgs::msg::Odometry m;
  m.header(header(seq, drone + "/odom"));
  m.child_frame_id(drone + "/base_link");
  m.pose().pose().position().x(1.0 * seq);
  m.pose().pose().position().z(2.0);
  m.pose().pose().orientation(yaw_quaternion(0.3));
  m.twist().twist().linear(vec(0.5, 0.0, 0.0));
  m.pose().covariance()[0] = 0.01;
  m.twist().covariance()[0] = 0.04;
  return m;
}

orcamesh_msgs::msg::Detections detections(const std::string& drone, std::int32_t seq, int n_tags) {
  orcamesh_msgs::msg::Detections m;
  m.header(header(seq, drone + "/camera_optical"));
  m.drone(drone);
  m.image_width_px(640);
  m.image_height_px(360);
  for (int i = 0; i < n_tags; ++i) {
    orcamesh_msgs::msg::TagDetection d;
    d.tag_id(i + 2);
    d.other_drone(other_than(drone));  // every tag on one other drone (one tag per hull face)
    d.family("tag36h11");
    d.center().x_px(320.0 + i);
    d.center().y_px(180.0);
    for (int k = 0; k < 4; ++k) {
      d.corners()[static_cast<std::size_t>(k)].x_px(310.0 + 20.0 * (k == 1 || k == 2));
      d.corners()[static_cast<std::size_t>(k)].y_px(170.0 + 20.0 * (k >= 2));
    }
    d.decision_margin(60.0);
    d.distance_m(3.5);
    m.detections().push_back(d);
  }
  return m;
}

orcamesh_msgs::msg::RelativeStates relative_states(const std::string& drone, std::int32_t seq) {
  orcamesh_msgs::msg::RelativeStates m;
  m.header(header(seq, "world"));
  m.drone(drone);
  orcamesh_msgs::msg::RelativeState s;
  s.other_drone(other_than(drone));
  s.other_tag_id(2);
  s.p_rel_world(vec(4.0, 0.1, 0.0));
  s.v_rel_world(vec(-1.0, 0.0, 0.0));
  for (int k = 0; k < 6; ++k) s.covariance()[static_cast<std::size_t>(k * 7)] = 0.1;
  s.tracked(true);
  s.age_s(0.0);
  s.track_duration_s(1.5);
  m.states().push_back(s);
  return m;
}

geometry_msgs::msg::TwistStamped twist(std::int32_t seq) {
  geometry_msgs::msg::TwistStamped m;
  m.header(header(seq, "world"));
  m.twist().linear(vec(1.0, 0.0, 0.0));
  return m;
}

orcamesh_msgs::msg::AvoidanceStatus avoidance_status(const std::string& drone, std::int32_t seq) {
  orcamesh_msgs::msg::AvoidanceStatus m;
  m.header(header(seq, "world"));
  m.drone(drone);
  m.mode(orcamesh_msgs::msg::AvoidanceStatus_Constants::MODE_NORMAL);
  m.mode_reason("avoiding");  // avoidance::to_string(Mode::kAvoiding)
  m.v_pref_world(vec(1, 0, 0));
  m.v_cmd_world(vec(0.9, 0.2, 0));
  m.feasible(true);
  orcamesh_msgs::msg::NeighbourConstraint c;
  c.other_drone(other_than(drone));
  c.other_tag_id(2);
  c.u(vec(-0.1, 0.2, 0));
  c.plane_point(vec(0.9, 0.2, 0));
  c.plane_normal(vec(0, 1, 0));
  c.active(true);
  m.neighbours().push_back(c);
  return m;
}

orcamesh_msgs::msg::MocapFrame mocap(std::int32_t seq) {
  orcamesh_msgs::msg::MocapFrame m;
  m.header(header(seq, "world"));
  m.source("sim");
  for (int i = 1; i <= 2; ++i) {
    orcamesh_msgs::msg::MocapBody b;
    b.name("drone" + std::to_string(i));
    b.pose_world_body().position().x(1.0 * i);
    b.pose_world_body().position().z(2.0);
    b.pose_world_body().orientation(yaw_quaternion(0.1 * i));
    b.v_world(vec(0.5, 0, 0));
    m.bodies().push_back(b);
  }
  return m;
}

const std::vector<std::string>& exchanged_topics() {
  static const std::vector<std::string> topics = {"camera/image",       "camera/camera_info", "odometry",
                                                  "detections",         "relative_states",    "preferred_velocity",
                                                  "cmd_velocity",       "avoidance/status",   "mocap"};
  return topics;
}

}  // namespace orcamesh::mesh::testing
