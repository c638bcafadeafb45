#include "orcamesh/test_peer/hostile.hpp"

#include <climits>

#include <opencv2/core.hpp>

#include "orcamesh/mesh/time.hpp"
#include "orcamesh/vision/tag_render.hpp"
#include "orcamesh/wire/image.hpp"

namespace orcamesh::test_peer {

builtin_interfaces::msg::Time max_stamp() {
  builtin_interfaces::msg::Time t;
  t.sec(INT32_MAX);
  t.nanosec(999999999u);
  return t;
}

std::vector<builtin_interfaces::msg::Time> hostile_stamps(double now_s, int burst) {
  std::vector<builtin_interfaces::msg::Time> out{max_stamp()};
  for (int k = 0; k < burst; ++k) out.push_back(mesh::from_seconds(now_s + 60.0 + 0.01 * k));
  return out;
}

namespace {
sensor_msgs::msg::Image layout(const std::string& drone, double stamp_s, const char* encoding, std::uint32_t width,
                               std::uint32_t height, std::uint32_t step, std::size_t bytes) {
  sensor_msgs::msg::Image m;
  m.header().stamp(mesh::from_seconds(stamp_s));
  m.header().frame_id(drone + "/camera_optical");
  m.encoding(encoding);
  m.width(width);
  m.height(height);
  m.step(step);
  m.is_bigendian(0);
  m.data().assign(bytes, 128);
  return m;
}
}  // namespace

std::vector<sensor_msgs::msg::Image> invalid_images(const std::string& drone, double now_s) {
  return {
      // mono16 with an odd step: OpenCV threw on it in the detector before the validator knew.
      layout(drone, now_s, "mono16", 640, 360, 1281, 1281u * 360u),
      // wider than the 4096 px bound.
      layout(drone, now_s, "mono8", 4097, 1, 4097, 4097),
      // claims 4 rows of 20 MB (80 MB > the 64 MiB bound); refused before its data is looked at.
      layout(drone, now_s, "mono8", 1, 4, 20000000, 0),
  };
}

sensor_msgs::msg::Image grey_image(const std::string& drone, double stamp_s, int width_px, int height_px) {
  const auto w = static_cast<std::uint32_t>(width_px), h = static_cast<std::uint32_t>(height_px);
  return layout(drone, stamp_s, "mono8", w, h, w, std::size_t{w} * h);
}

sensor_msgs::msg::Image tag_image(const std::string& drone, double stamp_s) {
  cv::Mat grey(360, 640, CV_8UC1, cv::Scalar(128));
  vision::render_tag(grey, "tag36h11", 4,
                     {Eigen::Vector2d(290, 150), Eigen::Vector2d(350, 150), Eigen::Vector2d(350, 210),
                      Eigen::Vector2d(290, 210)});
  return wire::encode_image(grey, stamp_s, drone);
}

sensor_msgs::msg::CameraInfo camera_info(const std::string& drone, double stamp_s) {
  sensor_msgs::msg::CameraInfo m;
  m.header().stamp(mesh::from_seconds(stamp_s));
  m.header().frame_id(drone + "/camera_optical");
  m.width(640);
  m.height(360);
  m.k({309.0, 0.0, 319.5, 0.0, 309.0, 179.5, 0.0, 0.0, 1.0});
  m.r({1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0});
  m.p({309.0, 0.0, 319.5, 0.0, 0.0, 309.0, 179.5, 0.0, 0.0, 0.0, 1.0, 0.0});
  return m;
}

nav_msgs::msg::Odometry hover_odometry(const std::string& drone, double stamp_s, double v_x_mps) {
  nav_msgs::msg::Odometry o;
  o.header().stamp(mesh::from_seconds(stamp_s));
  o.header().frame_id(drone + "/odom");
  o.child_frame_id(drone + "/base_link");
  o.pose().pose().orientation().w(1.0);
  o.twist().twist().linear().x(v_x_mps);
  return o;
}

orcamesh_msgs::msg::Detections tag_detections(const std::string& drone, double stamp_s) {
  orcamesh_msgs::msg::Detections det;
  det.header().stamp(mesh::from_seconds(stamp_s));
  det.header().frame_id(drone + "/camera_optical");
  det.drone(drone);
  det.image_width_px(640);
  det.image_height_px(360);
  orcamesh_msgs::msg::TagDetection tag;
  tag.tag_id(4);
  tag.other_drone("drone2");  // the detector names the drone a tag belongs to (its tag id -> drone map)
  tag.family("tag36h11");
  tag.center().x_px(319.5);
  tag.center().y_px(179.5);
  const double h = 0.5 * 0.2 * 309.0 / 3.0;  // half edge in px of a 0.2 m tag at 3 m
  const double cx[4] = {-h, h, h, -h}, cy[4] = {h, h, -h, -h};
  for (int k = 0; k < 4; ++k) {
    tag.corners()[static_cast<std::size_t>(k)].x_px(319.5 + cx[k]);
    tag.corners()[static_cast<std::size_t>(k)].y_px(179.5 + cy[k]);
  }
  tag.decision_margin(100.0);
  tag.hamming(0);
  tag.distance_m(3.0);
  det.detections().assign(1, tag);
  return det;
}

orcamesh_msgs::msg::MocapFrame mocap_frame(double stamp_s) {
  orcamesh_msgs::msg::MocapFrame f;
  f.header().stamp(mesh::from_seconds(stamp_s));
  f.header().frame_id("world");
  f.source("test_peer");
  for (const char* name : {"drone1", "drone2"}) {
    orcamesh_msgs::msg::MocapBody b;
    b.name(name);
    b.pose_world_body().orientation().w(1.0);
    b.pose_world_body().position().z(2.0);
    f.bodies().push_back(b);
  }
  return f;
}

geometry_msgs::msg::TwistStamped velocity(double stamp_s, double vx, double vy, double vz) {
  geometry_msgs::msg::TwistStamped t;
  t.header().stamp(mesh::from_seconds(stamp_s));
  t.header().frame_id("world");
  t.twist().linear().x(vx);
  t.twist().linear().y(vy);
  t.twist().linear().z(vz);
  return t;
}

}  // namespace orcamesh::test_peer
