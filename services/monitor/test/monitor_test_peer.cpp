// A small mesh participant for the monitor's tests: writes and reads TwistStamped topics.
//   monitor_test_peer --drone drone1 --name avoidance --write cmd_velocity --read preferred_velocity
//                     --rate 50 [--read-ns drone2] [mesh options]
// Writers publish at --rate Hz with the header stamp set to the write time; readers only count.
// Runs until SIGINT/SIGTERM or --duration s.
#include <atomic>
#include <chrono>
#include <iostream>
#include <memory>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "orcamesh/mesh/mesh.hpp"

namespace mesh = orcamesh::mesh;
using Twist = geometry_msgs::msg::TwistStamped;
using TwistPubSub = geometry_msgs::msg::TwistStampedPubSubType;

int main(int argc, char** argv) {
  CLI::App app{"monitor_test_peer"};
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  std::string name = "peer";
  std::vector<std::string> writes, reads;
  std::string read_ns;
  double rate_hz = 20.0, duration_s = 0.0, writer_lease_s = 0.0;
  app.add_option("--name", name, "service name (participant <drone>/<name>)");
  app.add_option("--write", writes, "topic to write (own namespace)");
  app.add_option("--read", reads, "topic to read");
  app.add_option("--read-ns", read_ns, "namespace of the --read topics (default: own)");
  app.add_option("--rate", rate_hz, "write rate, Hz")->check(CLI::PositiveNumber);
  app.add_option("--duration", duration_s, "stop after this many seconds (0 = on signal)");
  app.add_option("--writer-lease", writer_lease_s, "the writers' liveliness lease, s (default: the profile's)")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    auto& stop = mesh::ShutdownSignal::install();
    const mesh::MeshConfig cfg = mesh_options.resolve();
    mesh::Participant participant(cfg, name);
    // Set on a DDS thread, said once by the loop below; declared before the readers, so it
    // outlives their callbacks.
    std::atomic<bool> first_sample{false};
    bool first_sample_said = false;
    std::vector<mesh::Writer<TwistPubSub>> writers;
    std::vector<mesh::Reader<TwistPubSub>> readers;
    mesh::EndpointOptions writer_options;
    if (writer_lease_s > 0.0) writer_options.liveliness_lease_s = writer_lease_s;
    for (const auto& t : writes)
      writers.push_back(participant.make_writer<TwistPubSub>(t, mesh::QosKind::control, {}, writer_options));
    for (const auto& t : reads) {
      mesh::ReaderHandlers<Twist> h;
      h.on_sample = [&first_sample](const Twist&, const mesh::SampleMeta&) { first_sample.store(true); };
      mesh::EndpointOptions deadline_1s;
      deadline_1s.deadline_s = 1.0;
      readers.push_back(participant.make_reader<TwistPubSub>(t, mesh::QosKind::control, std::move(h), deadline_1s,
                                                             read_ns));
    }
    std::cout << "peer " << participant.name() << " up" << std::endl;
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
    const auto t0 = std::chrono::steady_clock::now();
    auto next = t0;
    while (!stop.requested()) {
      Twist msg;
      msg.header().stamp(mesh::wall_now());
      msg.header().frame_id("world");
      for (auto& w : writers) w.write(msg);
      if (!first_sample_said && first_sample.load()) {
        std::cout << "peer " << participant.name() << ": first sample read" << std::endl;
        first_sample_said = true;
      }
      next += period;
      std::this_thread::sleep_until(next);
      if (duration_s > 0 && std::chrono::steady_clock::now() - t0 > std::chrono::duration<double>(duration_s)) break;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "monitor_test_peer: " << e.what() << "\n";
    return 1;
  }
}
