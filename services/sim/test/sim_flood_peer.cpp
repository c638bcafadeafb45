// sim_flood_peer: test helper for the sim's end-of-run teardown. Writes rt/<d>/cmd_velocity for
// every drone named on the command line as fast as DDS takes it (a hover command stamped with
// the wall clock), and subscribes to each drone's images and odometry without ever reading
// them quickly (its handlers sleep), until SIGINT/SIGTERM. So commands are arriving in the sim
// at the moment its run ends and its readers and writers are torn down.
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "orcamesh/mesh/mesh.hpp"

namespace mesh = orcamesh::mesh;

int main(int argc, char** argv) {
  CLI::App app{"sim_flood_peer"};
  std::vector<std::string> drones{"drone1", "drone2"};
  app.add_option("--drones", drones);
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  CLI11_PARSE(app, argc, argv);
  auto& stop = mesh::ShutdownSignal::install();
  mesh::MeshConfig cfg = mesh_options.resolve();
  cfg.drone = drones.front();
  mesh::Participant participant(cfg, "sim_flood_peer");
  std::vector<mesh::Writer<geometry_msgs::msg::TwistStampedPubSubType>> cmds;
  std::vector<mesh::Reader<sensor_msgs::msg::ImagePubSubType>> images;
  std::vector<mesh::Reader<nav_msgs::msg::OdometryPubSubType>> odoms;
  for (const std::string& d : drones) {
    cmds.push_back(participant.make_writer<geometry_msgs::msg::TwistStampedPubSubType>(
        mesh::topics::cmd_velocity, mesh::QosKind::control, {}, {}, d));
    mesh::ReaderHandlers<sensor_msgs::msg::Image> hi;
    hi.on_sample = [](const sensor_msgs::msg::Image&, const mesh::SampleMeta&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));  // a slow reader
    };
    images.push_back(participant.make_reader<sensor_msgs::msg::ImagePubSubType>(
        mesh::topics::camera_image, mesh::QosKind::sensor, std::move(hi), {}, d));
    mesh::ReaderHandlers<nav_msgs::msg::Odometry> ho;
    ho.on_sample = [](const nav_msgs::msg::Odometry&, const mesh::SampleMeta&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    };
    odoms.push_back(participant.make_reader<nav_msgs::msg::OdometryPubSubType>(
        mesh::topics::odometry, mesh::QosKind::sensor, std::move(ho), {}, d));
  }
  geometry_msgs::msg::TwistStamped t;
  t.header().frame_id("world");
  std::uint64_t written = 0;
  while (!stop.requested()) {
    t.header().stamp(mesh::wall_now());
    for (auto& w : cmds) written += w.write(t) ? 1 : 0;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  std::printf("flood_written=%llu\n", static_cast<unsigned long long>(written));
  return 0;
}
