// A drone-side peer of orcamesh_sim for its DDS test: reads drone1's camera image, camera info
// and odometry and the world's mocap, commands drone1 forward on cmd_velocity, and prints what
// arrived. Rates are computed from the samples' own stamps (simulated time), not wall time.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "orcamesh/mesh/mesh.hpp"

namespace mesh = orcamesh::mesh;

namespace {

struct StampLog {
  std::mutex mutex;
  std::vector<double> stamps;
  void add(double s) {
    std::lock_guard<std::mutex> lock(mutex);
    stamps.push_back(s);
  }
  // Rate from stamps and the largest deviation of a stamp gap from a multiple of 1/rate.
  void report(const char* name, double nominal_hz) {
    std::lock_guard<std::mutex> lock(mutex);
    const std::size_t n = stamps.size();
    double rate = 0.0, worst = 0.0;
    if (n >= 2) {
      rate = static_cast<double>(n - 1) / (stamps.back() - stamps.front());
      for (std::size_t k = 1; k < n; ++k) {
        const double gap = (stamps[k] - stamps[k - 1]) * nominal_hz;
        worst = std::max(worst, std::abs(gap - std::round(gap)) / nominal_hz);
      }
    }
    std::printf("%s count=%zu rate_hz=%.3f worst_gap_error_s=%.6f\n", name, n, rate, worst);
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sim_test_peer"};
  double seconds = 4.0;
  app.add_option("--seconds", seconds);
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  CLI11_PARSE(app, argc, argv);
  mesh::MeshConfig cfg = mesh_options.resolve();
  cfg.drone = "drone1";
  mesh::Participant participant(cfg, "sim_test_peer");

  StampLog images, odom, mocap, infos;
  std::atomic<double> last_odom_stamp{0.0};
  std::atomic<double> drone1_x{NAN};
  std::atomic<std::uint32_t> width{0}, height{0};
  std::atomic<double> fx{0.0};

  mesh::ReaderHandlers<sensor_msgs::msg::Image> hi;
  hi.on_sample = [&](const sensor_msgs::msg::Image& m, const mesh::SampleMeta&) {
    images.add(mesh::to_seconds(m.header().stamp()));
    width = m.width();
    height = m.height();
  };
  auto ri = participant.make_reader<sensor_msgs::msg::ImagePubSubType>(mesh::topics::camera_image,
                                                                        mesh::QosKind::sensor, std::move(hi));
  mesh::ReaderHandlers<sensor_msgs::msg::CameraInfo> hc;
  hc.on_sample = [&](const sensor_msgs::msg::CameraInfo& m, const mesh::SampleMeta&) {
    infos.add(mesh::to_seconds(m.header().stamp()));
    fx = m.k()[0];
  };
  auto rc = participant.make_reader<sensor_msgs::msg::CameraInfoPubSubType>(mesh::topics::camera_info,
                                                                             mesh::QosKind::status, std::move(hc));
  mesh::ReaderHandlers<nav_msgs::msg::Odometry> ho;
  ho.on_sample = [&](const nav_msgs::msg::Odometry& m, const mesh::SampleMeta&) {
    const double s = mesh::to_seconds(m.header().stamp());
    odom.add(s);
    last_odom_stamp = s;
  };
  auto ro = participant.make_reader<nav_msgs::msg::OdometryPubSubType>(mesh::topics::odometry,
                                                                        mesh::QosKind::sensor, std::move(ho));
  mesh::ReaderHandlers<orcamesh_msgs::msg::MocapFrame> hm;
  hm.on_sample = [&](const orcamesh_msgs::msg::MocapFrame& m, const mesh::SampleMeta&) {
    mocap.add(mesh::to_seconds(m.header().stamp()));
    for (const auto& b : m.bodies()) {
      if (b.name() == "drone1") drone1_x = b.pose_world_body().position().x();
    }
  };
  auto rm = participant.make_reader<orcamesh_msgs::msg::MocapFramePubSubType>(
      mesh::topics::mocap, mesh::QosKind::control, std::move(hm), {}, mesh::topics::world);
  // The pilot's preferred velocity for drone1 (when an orcamesh_pilot runs beside the sim).
  StampLog preferred;
  std::atomic<double> preferred_vx{NAN};
  mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> hp;
  hp.on_sample = [&](const geometry_msgs::msg::TwistStamped& m, const mesh::SampleMeta&) {
    preferred.add(mesh::to_seconds(m.header().stamp()));
    preferred_vx = m.twist().linear().x();
  };
  auto rp = participant.make_reader<geometry_msgs::msg::TwistStampedPubSubType>(mesh::topics::preferred_velocity,
                                                                               mesh::QosKind::control, std::move(hp));
  auto cmd = participant.make_writer<geometry_msgs::msg::TwistStampedPubSubType>(mesh::topics::cmd_velocity,
                                                                                mesh::QosKind::control);

  // Wait for the first odometry and mocap (discovery; the two are separate readers, matched in
  // either order), then command forward for `seconds`.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while ((last_odom_stamp.load() == 0.0 || std::isnan(drone1_x.load())) && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const double x0 = drone1_x.load();
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                          std::chrono::duration<double>(seconds));
  geometry_msgs::msg::TwistStamped t;
  t.header().frame_id("world");
  t.twist().linear().x(0.5);
  while (std::chrono::steady_clock::now() < end) {
    t.header().stamp(mesh::from_seconds(last_odom_stamp.load()));
    cmd.write(t);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // Stop commanding: after the command deadline / timeout the vehicle must hover. Judged on
  // the mocap truth 2 s later (its own clock), not on wall-clock timing of events.
  std::atomic<double> drone1_speed{NAN};
  {
    mesh::ReaderHandlers<orcamesh_msgs::msg::MocapFrame> hs;
    hs.on_sample = [&](const orcamesh_msgs::msg::MocapFrame& m, const mesh::SampleMeta&) {
      for (const auto& b : m.bodies()) {
        if (b.name() == "drone1") drone1_speed = std::hypot(b.v_world().x(), b.v_world().y());
      }
    };
    auto rs = participant.make_reader<orcamesh_msgs::msg::MocapFramePubSubType>(
        mesh::topics::mocap, mesh::QosKind::control, std::move(hs), {}, mesh::topics::world);
    std::this_thread::sleep_for(std::chrono::milliseconds(3000));
    std::printf("drone1_speed_after_stop=%.3f\n", drone1_speed.load());
  }
  images.report("image", 30.0);
  infos.report("camera_info", 1.0);  // latched: with the first frame, then every 30th
  odom.report("odometry", 60.0);
  mocap.report("mocap", 100.0);
  preferred.report("preferred_velocity", 20.0);
  std::printf("preferred_vx=%.3f\n", preferred_vx.load());
  std::printf("image_size=%ux%u fx=%.3f drone1_dx=%.3f\n", width.load(), height.load(), fx.load(),
              drone1_x.load() - x0);
  return 0;
}
