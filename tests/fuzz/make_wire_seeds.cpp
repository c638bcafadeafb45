// Writes the message harnesses' seed corpus: real valid samples of every message type, each
// serialized by its generated type support exactly as a Writer sends it (CDR encapsulation +
// body). The samples are the mesh tests' (common/mesh/test/sample_messages.cpp) and the wire
// encoders' output of core values (orcamesh::wire), in namespace drone1.
//   fuzz_make_wire_seeds OUT_DIR     writes OUT_DIR/<harness>/<name>.cdr (folders must exist)
// tests/fuzz/make-seeds.sh runs it; the files are committed under tests/fuzz/corpus/.
#include <cstdio>
#include <fstream>
#include <string>

#include <opencv2/core.hpp>

#include "orcamesh/mesh/messages.hpp"
#include "orcamesh/wire/wire.hpp"
#include "orcamesh/wire/world.hpp"
#include "sample_messages.hpp"

namespace {

std::string g_out;

template <class PubSubType>
void write(const std::string& harness, const std::string& name, typename PubSubType::type m) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  if (!type.serialize(&m, &payload)) throw std::runtime_error("cannot serialize " + harness + "/" + name);
  const std::string path = g_out + "/" + harness + "/" + name + ".cdr";
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(payload.data), payload.length);
  if (!f) throw std::runtime_error("cannot write " + path);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace orcamesh;
  namespace t = mesh::testing;
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  g_out = argv[1];
  const std::string d = "drone1";
  const double now_s = 1765900000.25;
  try {
    using namespace orcamesh_msgs::msg;
    write<sensor_msgs::msg::ImagePubSubType>("fuzz_image", "sample_64x36", t::image(d, 1));
    cv::Mat grey(36, 64, CV_8UC1, cv::Scalar(255));
    grey(cv::Rect(20, 8, 20, 20)).setTo(0);
    grey(cv::Rect(25, 13, 10, 10)).setTo(255);
    write<sensor_msgs::msg::ImagePubSubType>("fuzz_image", "encoded_square", wire::encode_image(grey, now_s, d));
    for (const char* enc : {"mono16", "rgb8", "bgra8"}) {
      sensor_msgs::msg::Image m = t::image(d, 2, 16, 9);
      const int bpp = wire::bytes_per_pixel(enc);
      m.encoding(enc);
      m.step(16u * static_cast<std::uint32_t>(bpp));
      m.data(std::vector<std::uint8_t>(m.step() * m.height(), 0x80));
      write<sensor_msgs::msg::ImagePubSubType>("fuzz_image", std::string("layout_") + enc, m);
    }

    write<sensor_msgs::msg::CameraInfoPubSubType>("fuzz_camera_info", "sample", t::camera_info(d, 1));
    write<sensor_msgs::msg::CameraInfoPubSubType>(
        "fuzz_camera_info", "ardrone",
        wire::encode_camera_info(vision::CameraModel::from_horizontal_fov(640, 360, 1.6057), now_s, d));

    write<nav_msgs::msg::OdometryPubSubType>("fuzz_odometry", "sample", t::odometry(d, 1));
    estimation::OdometrySample o;
    o.stamp_s = now_s;
    o.v_world_mps = estimation::Vec3(0.7, -0.1, 0.05);
    o.q_world_body = estimation::Quat(Eigen::AngleAxisd(0.3, estimation::Vec3::UnitZ()));
    write<nav_msgs::msg::OdometryPubSubType>("fuzz_odometry", "encoded", wire::encode_odometry(o, d));

    write<geometry_msgs::msg::TwistStampedPubSubType>("fuzz_twist_stamped", "sample", t::twist(1));
    write<geometry_msgs::msg::TwistStampedPubSubType>(
        "fuzz_twist_stamped", "encoded", wire::encode_velocity({now_s, avoidance::Vec3(0.7, 0.0, 0.0)}));

    for (int n : {0, 1, 3}) {
      write<DetectionsPubSubType>("fuzz_detections", "sample_" + std::to_string(n) + "_tags", t::detections(d, 1, n));
    }
    vision::DetectionFrame backlit;  // a back-lit camera's frame: nothing seen, too little contrast
    backlit.stamp_s = now_s;
    backlit.camera = 1;
    backlit.image_contrast = 4.0;
    backlit.camera_blind = true;
    write<DetectionsPubSubType>("fuzz_detections", "encoded_blind_camera",
                                wire::encode_detections(backlit, {d, "tag36h11", 640, 360}));
    write<RelativeStatesPubSubType>("fuzz_relative_states", "sample", t::relative_states(d, 1));
    avoidance::RelativeStates rs;
    rs.stamp_s = now_s;
    avoidance::RelativeTrack head_on;
    head_on.drone = "drone2";
    head_on.p_rel_world_m = avoidance::Vec3(4.0, 0.05, 0.0);
    head_on.v_rel_world_mps = avoidance::Vec3(-1.4, 0.0, 0.0);
    head_on.covariance = avoidance::Mat6::Identity() * 0.01;
    rs.tracks.push_back(head_on);
    write<RelativeStatesPubSubType>("fuzz_relative_states", "encoded_head_on", wire::encode_relative_states(rs, d));
    rs.blind_cameras = 0b001;  // the forward camera back-lit
    write<RelativeStatesPubSubType>("fuzz_relative_states", "encoded_front_blind", wire::encode_relative_states(rs, d));

    write<AvoidanceStatusPubSubType>("fuzz_avoidance_status", "sample", t::avoidance_status(d, 1));
    write<MocapFramePubSubType>("fuzz_mocap_frame", "sample", t::mocap(1));

    MeshStats stats;
    stats.header(t::odometry(d, 1).header());
    stats.drone(d);
    stats.participant(d + "/estimator");
    EndpointStats e;
    e.topic("rt/drone1/odometry");
    e.type("nav_msgs::msg::dds_::Odometry_");
    e.received(120);
    e.matched(1);
    e.last_rejection("header.frame_id '' is not the expected 'drone1/odom'");
    stats.endpoints({e, e});
    write<MeshStatsPubSubType>("fuzz_mesh_stats", "sample", stats);
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "fuzz_make_wire_seeds: %s\n", ex.what());
    return 1;
  }
  return 0;
}
