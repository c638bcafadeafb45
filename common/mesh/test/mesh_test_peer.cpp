// A small peer process for the mesh tests: writes or reads every message type of idl/ over a
// real DDS domain, with the standard mesh command-line options.
//
//   mesh_test_peer --mode write [--rate-hz 20] [--duration-s 10] [--write-for-s S]
//                  [--malformed-every K] [--topics a,b] [mesh options]
//   mesh_test_peer --mode read  [--duration-s 10] [--min-samples 3] [--topics a,b] [mesh options]
//   mesh_test_peer --mode observe [--expect odometry] [--duration-s 10] [mesh options, e.g. --super-client]
//
// Malformed samples (every K-th, K > 0) carry header.stamp.nanosec == 123 as a marker.
// read mode prints "topic <t> valid <n> rejected <r> received <c> marked <m> lost <l>" per topic and
// exits 0 when every topic got >= min-samples valid samples, 2 on timeout, 3 when a marked
// (malformed) sample was delivered. SIGINT/SIGTERM end either mode cleanly with exit 0
// (read mode: with the usual code).

#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <thread>

#include "orcamesh/mesh/mesh.hpp"
#include "sample_messages.hpp"

namespace mesh = orcamesh::mesh;
namespace t = orcamesh::mesh::testing;

namespace {

constexpr std::uint32_t kMarker = 123;

template <class M>
M mark(M m) {
  m.header().stamp().nanosec(kMarker);
  return m;
}

struct Writers {
  mesh::Writer<sensor_msgs::msg::ImagePubSubType> image;
  mesh::Writer<sensor_msgs::msg::CameraInfoPubSubType> info;
  mesh::Writer<nav_msgs::msg::OdometryPubSubType> odom;
  mesh::Writer<orcamesh_msgs::msg::DetectionsPubSubType> det;
  mesh::Writer<orcamesh_msgs::msg::RelativeStatesPubSubType> rel;
  mesh::Writer<geometry_msgs::msg::TwistStampedPubSubType> pref;
  mesh::Writer<geometry_msgs::msg::TwistStampedPubSubType> cmd;
  mesh::Writer<orcamesh_msgs::msg::AvoidanceStatusPubSubType> status;
  mesh::Writer<orcamesh_msgs::msg::MocapFramePubSubType> mocap;
};

bool wanted(const std::vector<std::string>& topics, const std::string& name) {
  return topics.empty() || std::find(topics.begin(), topics.end(), name) != topics.end();
}

int run_writer(mesh::Participant& p, const std::vector<std::string>& topics, double rate_hz, double duration_s,
               double write_for_s, int malformed_every, std::uint32_t w, std::uint32_t h) {
  using K = mesh::QosKind;
  namespace tp = mesh::topics;
  Writers ws;
  const std::string d = p.config().drone;
  if (wanted(topics, "camera/image")) ws.image = p.make_writer<sensor_msgs::msg::ImagePubSubType>(tp::camera_image, K::sensor);
  if (wanted(topics, "camera/camera_info")) ws.info = p.make_writer<sensor_msgs::msg::CameraInfoPubSubType>(tp::camera_info, K::status);
  if (wanted(topics, "odometry")) ws.odom = p.make_writer<nav_msgs::msg::OdometryPubSubType>(tp::odometry, K::sensor);
  if (wanted(topics, "detections")) ws.det = p.make_writer<orcamesh_msgs::msg::DetectionsPubSubType>(tp::detections, K::control);
  if (wanted(topics, "relative_states")) ws.rel = p.make_writer<orcamesh_msgs::msg::RelativeStatesPubSubType>(tp::relative_states, K::control);
  if (wanted(topics, "preferred_velocity")) ws.pref = p.make_writer<geometry_msgs::msg::TwistStampedPubSubType>(tp::preferred_velocity, K::control);
  if (wanted(topics, "cmd_velocity")) ws.cmd = p.make_writer<geometry_msgs::msg::TwistStampedPubSubType>(tp::cmd_velocity, K::control);
  if (wanted(topics, "avoidance/status")) ws.status = p.make_writer<orcamesh_msgs::msg::AvoidanceStatusPubSubType>(tp::avoidance_status, K::status);
  if (wanted(topics, "mocap")) ws.mocap = p.make_writer<orcamesh_msgs::msg::MocapFramePubSubType>(tp::mocap, K::control, {}, {}, tp::world);
  std::cout << "READY" << std::endl;

  auto& stop = mesh::ShutdownSignal::install();
  const auto start = std::chrono::steady_clock::now();
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  auto next = start;
  bool stopped_writing = false;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::int32_t seq = 1; !stop.requested(); ++seq) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > duration_s) break;
    if (write_for_s >= 0 && elapsed > write_for_s) {
      if (!stopped_writing) std::cout << "STOPPED_WRITING" << std::endl;
      stopped_writing = true;
    }
    if (!stopped_writing) {
      const bool bad = malformed_every > 0 && seq % malformed_every == 0;
      if (ws.image) {
        auto m = t::image(d, seq, w, h);
        if (bad) m.data().pop_back();  // data size != step * height
        ws.image.write(bad ? mark(m) : m);
      }
      if (ws.info) {
        auto m = t::camera_info(d, seq);
        if (bad) m.k()[0] = nan;
        ws.info.write(bad ? mark(m) : m);
      }
      if (ws.odom) {
        auto m = t::odometry(d, seq);
        if (bad) m.header().frame_id("mars/odom");  // unknown frame
        ws.odom.write(bad ? mark(m) : m);
      }
      if (ws.det) {
        auto m = t::detections(d, seq, seq % 3);  // also empty ones
        if (bad) m = t::detections(d, seq, 1), m.detections()[0].distance_m(-1.0);
        ws.det.write(bad ? mark(m) : m);
      }
      if (ws.rel) {
        auto m = t::relative_states(d, seq);
        if (bad) m.states()[0].p_rel_world().x(nan);
        ws.rel.write(bad ? mark(m) : m);
      }
      if (ws.pref) {
        auto m = t::twist(seq);
        if (bad) m.twist().linear().y(std::numeric_limits<double>::infinity());
        ws.pref.write(bad ? mark(m) : m);
      }
      if (ws.cmd) {
        auto m = t::twist(seq);
        if (bad) m.twist().linear().x(nan);
        ws.cmd.write(bad ? mark(m) : m);
      }
      if (ws.status) {
        auto m = t::avoidance_status(d, seq);
        if (bad) m.mode(99);
        ws.status.write(bad ? mark(m) : m);
      }
      if (ws.mocap) {
        auto m = t::mocap(seq);
        if (bad) m.bodies()[0].pose_world_body().orientation().w(3.0);
        ws.mocap.write(bad ? mark(m) : m);
      }
    }
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    const auto now = std::chrono::steady_clock::now();
    if (next > now) stop.wait_for(std::chrono::duration_cast<std::chrono::milliseconds>(next - now));
  }
  return 0;
}

struct Tally {
  std::atomic<int> valid{0};
  std::atomic<int> marked{0};
};

template <class PST>
mesh::Reader<PST> make_counting_reader(mesh::Participant& p, std::string_view topic, mesh::QosKind kind, Tally& tally,
                                       std::string_view ns = {}) {
  mesh::ReaderHandlers<typename PST::type> h;
  h.on_sample = [&tally](const typename PST::type& m, const mesh::SampleMeta&) {
    if (m.header().stamp().nanosec() == kMarker) tally.marked.fetch_add(1);
    tally.valid.fetch_add(1);
  };
  return p.make_reader<PST>(topic, kind, std::move(h), {}, ns);
}

int run_reader(mesh::Participant& p, const std::vector<std::string>& topics, double duration_s, int min_samples) {
  using K = mesh::QosKind;
  namespace tp = mesh::topics;
  std::map<std::string, Tally> tallies;
  std::map<std::string, std::function<mesh::EndpointStats()>> stats;
  std::vector<std::shared_ptr<void>> keep;
  auto add = [&](const std::string& name, auto reader) {
    auto r = std::make_shared<decltype(reader)>(std::move(reader));
    stats[name] = [r] { return r->stats(); };
    keep.push_back(r);
  };
  for (const std::string& name : t::exchanged_topics()) {
    if (!wanted(topics, name)) continue;
    Tally& tally = tallies[name];
    if (name == "camera/image") add(name, make_counting_reader<sensor_msgs::msg::ImagePubSubType>(p, name, K::sensor, tally));
    if (name == "camera/camera_info") add(name, make_counting_reader<sensor_msgs::msg::CameraInfoPubSubType>(p, name, K::status, tally));
    if (name == "odometry") add(name, make_counting_reader<nav_msgs::msg::OdometryPubSubType>(p, name, K::sensor, tally));
    if (name == "detections") add(name, make_counting_reader<orcamesh_msgs::msg::DetectionsPubSubType>(p, name, K::control, tally));
    if (name == "relative_states") add(name, make_counting_reader<orcamesh_msgs::msg::RelativeStatesPubSubType>(p, name, K::control, tally));
    if (name == "preferred_velocity") add(name, make_counting_reader<geometry_msgs::msg::TwistStampedPubSubType>(p, name, K::control, tally));
    if (name == "cmd_velocity") add(name, make_counting_reader<geometry_msgs::msg::TwistStampedPubSubType>(p, name, K::control, tally));
    if (name == "avoidance/status") add(name, make_counting_reader<orcamesh_msgs::msg::AvoidanceStatusPubSubType>(p, name, K::status, tally));
    if (name == "mocap") add(name, make_counting_reader<orcamesh_msgs::msg::MocapFramePubSubType>(p, name, K::control, tally, tp::world));
  }
  std::cout << "READY" << std::endl;
  auto& stop = mesh::ShutdownSignal::install();
  const auto start = std::chrono::steady_clock::now();
  bool all = false;
  while (!stop.requested()) {
    all = true;
    for (auto& [name, tally] : tallies) all = all && tally.valid.load() >= min_samples;
    if (all) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > duration_s) break;
    stop.wait_for(std::chrono::milliseconds(20));
  }
  int marked = 0;
  for (auto& [name, tally] : tallies) {
    const auto s = stats[name]();
    marked += tally.marked.load();
    std::cout << "topic " << name << " valid " << tally.valid.load() << " rejected " << s.rejected << " received "
              << s.received << " marked " << tally.marked.load() << " lost " << s.samples_lost << " last_rejection '" << s.last_rejection << "'"
              << std::endl;
  }
  if (marked > 0) return 3;
  return all ? 0 : 2;
}

// observe mode: no endpoints of its own (but its mesh/stats writer); watches discovery. Exits
// 0 as soon as it knows a writer and a reader of rt/<drone>/<expect> owned by OTHER
// participants, else 2 after duration_s. Prints "endpoint writer|reader <topic> <participant>"
// for every endpoint of another participant it knows at the end.
int run_observer(mesh::Participant& p, const std::string& expect, double duration_s) {
  auto& stop = mesh::ShutdownSignal::install();
  const std::string topic = mesh::topics::name(p.config().drone, expect);
  const auto start = std::chrono::steady_clock::now();
  mesh::DiscoveryGraph g;
  bool found = false;
  while (!stop.requested()) {
    g = p.discovery().snapshot();
    std::map<std::string, std::string> names;
    std::string own;
    for (const auto& q : g.participants) {
      names[q.guid_prefix] = q.name;
      if (q.local) own = q.guid_prefix;
    }
    bool w = false, r = false;
    for (const auto& e : g.endpoints) {
      if (e.participant_guid_prefix == own || e.topic != topic) continue;
      (e.is_writer ? w : r) = true;
    }
    found = w && r;
    if (found || std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > duration_s) {
      for (const auto& e : g.endpoints) {
        if (e.participant_guid_prefix == own) continue;
        std::cout << "endpoint " << (e.is_writer ? "writer " : "reader ") << e.topic << " " << names[e.participant_guid_prefix]
                  << "\n";
      }
      break;
    }
    stop.wait_for(std::chrono::milliseconds(50));
  }
  std::cout << (found ? "observed: yes" : "observed: no") << std::endl;
  return found ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mesh test peer: writes or reads every message type"};
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  std::string mode;
  std::vector<std::string> topics;
  double rate_hz = 20.0, duration_s = 10.0, write_for_s = -1.0;
  int malformed_every = 0, min_samples = 3;
  std::uint32_t width = 64, height = 36;
  std::string expect = "odometry";
  app.add_option("--mode", mode, "write | read | observe")->required()->check(CLI::IsMember({"write", "read", "observe"}));
  app.add_option("--expect", expect, "observe mode: relative topic whose writer and reader must be discovered");
  app.add_option("--topics", topics, "relative topic names (default: all)")->delimiter(',');
  app.add_option("--rate-hz", rate_hz, "write rate")->check(CLI::Range(0.1, 1000.0));
  app.add_option("--duration-s", duration_s, "run at most this long");
  app.add_option("--write-for-s", write_for_s, "write mode: stop writing after this long, keep running");
  app.add_option("--malformed-every", malformed_every, "write mode: every K-th sample malformed (0: none)");
  app.add_option("--min-samples", min_samples, "read mode: valid samples needed per topic");
  app.add_option("--image-width", width, "write mode: image width px");
  app.add_option("--image-height", height, "write mode: image height px");
  CLI11_PARSE(app, argc, argv);
  try {
    mesh::ShutdownSignal::install();
    mesh::Participant participant(mesh_options.resolve(), "test_" + std::string(mode == "write" ? "writer" : mode == "read" ? "reader" : "observer"));
    if (mode == "observe") return run_observer(participant, expect, duration_s);
    if (mode == "write") return run_writer(participant, topics, rate_hz, duration_s, write_for_s, malformed_every, width, height);
    return run_reader(participant, topics, duration_s, min_samples);
  } catch (const std::exception& e) {
    std::cerr << "mesh_test_peer: " << e.what() << std::endl;
    return 1;
  }
}
