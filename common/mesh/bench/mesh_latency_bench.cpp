// Latency of the mesh library vs a plain Fast DDS pair with the same QoS, between two processes
// on this host (localhost mode: shared memory + UDP on loopback), in the same run.
//
//   mesh_latency_bench [--rounds 4] [--samples 150] [--rate-hz 30] [--domain 201] [--rt]
//
// For each message (a small TwistStamped on the control QoS; a 640x360 mono8 Image on the
// sensor QoS) and each implementation (library; plain Fast DDS with the same participant
// settings and the same XML profiles) it starts a reader process, then a writer process that
// waits for the match and sends warm-up + N samples at the given rate. Each sample carries the
// writer's CLOCK_MONOTONIC time (shared by processes of one host) in header.stamp; the reader
// records receive time - send time. Prints median and p99 one-way latency per case.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <sys/wait.h>
#include <sched.h>
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <mutex>
#include <thread>
#include <vector>

#include "orcamesh/mesh/mesh.hpp"

namespace mesh = orcamesh::mesh;
namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;

namespace {

constexpr int kWarmup = 30;

std::int64_t mono_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
void stamp(std_msgs::msg::Header& h, std::int64_t ns, std::int32_t seq) {
  h.stamp().sec(static_cast<std::int32_t>(ns / 1000000000LL));
  h.stamp().nanosec(static_cast<std::uint32_t>(ns % 1000000000LL));
  h.frame_id(std::to_string(seq));  // replaced below for validated topics
}
std::int64_t stamp_ns(const std_msgs::msg::Header& h) {
  return static_cast<std::int64_t>(h.stamp().sec()) * 1000000000LL + h.stamp().nanosec();
}

sensor_msgs::msg::Image make_image(const std::string& drone) {
  sensor_msgs::msg::Image m;
  m.header().frame_id(drone + "/camera_optical");
  m.width(640);
  m.height(360);
  m.encoding("mono8");
  m.step(640);
  m.data().assign(640u * 360u, 0x55);
  return m;
}
geometry_msgs::msg::TwistStamped make_twist() {
  geometry_msgs::msg::TwistStamped m;
  m.header().frame_id("world");
  m.twist().linear().x(1.0);
  return m;
}

// ---- results collected by a reader process ------------------------------------------------
struct Latencies {
  std::mutex m;
  std::vector<double> us;
  std::atomic<int> seen{0};
  void add(std::int64_t sent_ns) {
    const std::int64_t now = mono_ns();
    const int n = seen.fetch_add(1);
    if (n < kWarmup) return;
    std::lock_guard l(m);
    us.push_back(static_cast<double>(now - sent_ns) * 1e-3);
  }
};

void print_result(Latencies& l) {
  std::lock_guard lock(l.m);
  auto v = l.us;
  std::sort(v.begin(), v.end());
  if (v.empty()) {
    std::printf("LAT\nRESULT n 0\n");
    return;
  }
  std::printf("LAT");
  for (double x : v) std::printf(" %.1f", x);
  std::printf("\nRESULT n %zu\n", v.size());
  std::fflush(stdout);
}

// ---- plain Fast DDS, with the settings the library uses in localhost mode ------------------
fdds::DomainParticipant* plain_participant(int domain, const std::string& qos_file) {
  auto* f = fdds::DomainParticipantFactory::get_instance();
  f->load_XML_profiles_file(qos_file);
  fdds::DomainParticipantQos q = fdds::PARTICIPANT_QOS_DEFAULT;
  q.name("bench_plain");
  q.transport().use_builtin_transports = false;
  q.transport().send_socket_buffer_size = 4u << 20;
  q.transport().listen_socket_buffer_size = 4u << 20;
  auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
  shm->segment_size(8u << 20);
  shm->max_message_size(4u << 20);
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->sendBufferSize = udp->receiveBufferSize = 4u << 20;
  udp->interfaceWhiteList = {"127.0.0.1"};
  udp->maxInitialPeersRange = 32;
  q.transport().user_transports = {shm, udp};
  q.wire_protocol().builtin.discovery_config.leaseDuration = eprosima::fastrtps::Duration_t(5, 0);
  q.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(1, 0);
  frtps::Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  frtps::IPLocator::setIPv4(l, "127.0.0.1");
  q.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(l);
  q.wire_protocol().builtin.initialPeersList.push_back(l);
  return f->create_participant(static_cast<fdds::DomainId_t>(domain), q);
}

template <class PST>
class PlainReader : public fdds::DataReaderListener {
 public:
  explicit PlainReader(Latencies& l) : lat(l) {}
  void on_data_available(fdds::DataReader* r) override {
    fdds::SampleInfo info;
    while (r->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) lat.add(stamp_ns(sample.header()));
    }
  }
  Latencies& lat;
  typename PST::type sample;
};

template <class PST>
int plain_reader(int domain, const std::string& qos_file, const std::string& topic, const std::string& profile, int n) {
  auto* p = plain_participant(domain, qos_file);
  fdds::TypeSupport ts(new PST());
  ts.register_type(p);
  auto* t = p->create_topic(topic, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  auto* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos rq;
  sub->get_datareader_qos_from_profile(profile + "_reader", rq);
  Latencies lat;
  PlainReader<PST> listener(lat);
  auto* r = sub->create_datareader(t, rq, &listener);
  std::printf("READY\n");
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  while (lat.seen.load() < n + kWarmup && std::chrono::steady_clock::now() - start < std::chrono::seconds(120)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  print_result(lat);
  sub->delete_datareader(r);
  p->delete_subscriber(sub);
  p->delete_topic(t);
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
  return 0;
}

template <class PST, class Make>
int plain_writer(int domain, const std::string& qos_file, const std::string& topic, const std::string& profile, int n,
                 double rate_hz, Make make) {
  auto* p = plain_participant(domain, qos_file);
  fdds::TypeSupport ts(new PST());
  ts.register_type(p);
  auto* t = p->create_topic(topic, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  auto* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::DataWriterQos wq;
  pub->get_datawriter_qos_from_profile(profile + "_writer", wq);
  auto* w = pub->create_datawriter(t, wq);
  fdds::PublicationMatchedStatus st;
  for (int i = 0; i < 1000; ++i) {
    w->get_publication_matched_status(st);
    if (st.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let the reader side settle too
  auto m = make();
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < n + kWarmup; ++i) {
    const std::string frame = m.header().frame_id();
    stamp(m.header(), mono_ns(), i);
    m.header().frame_id(frame);
    w->write(&m);
    next += period;
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  pub->delete_datawriter(w);
  p->delete_publisher(pub);
  p->delete_topic(t);
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
  return 0;
}

// ---- the library ----------------------------------------------------------------------------
mesh::MeshConfig lib_config(int domain) {
  mesh::MeshConfig c;
  c.domain_id = domain;
  c.drone = "bench";
  c.stats_period_s = 0;  // same work as the plain pair
  return c;
}

template <class PST>
int lib_reader(int domain, std::string_view topic, mesh::QosKind kind, int n) {
  mesh::Participant p(lib_config(domain), "bench_reader");
  Latencies lat;
  mesh::ReaderHandlers<typename PST::type> h;
  h.on_sample = [&lat](const typename PST::type& m, const mesh::SampleMeta&) { lat.add(stamp_ns(m.header())); };
  auto r = p.make_reader<PST>(topic, kind, std::move(h));
  std::printf("READY\n");
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  while (lat.seen.load() < n + kWarmup && std::chrono::steady_clock::now() - start < std::chrono::seconds(120)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  print_result(lat);
  return 0;
}

template <class PST, class Make>
int lib_writer(int domain, std::string_view topic, mesh::QosKind kind, int n, double rate_hz, Make make) {
  mesh::Participant p(lib_config(domain), "bench_writer");
  auto w = p.make_writer<PST>(topic, kind);
  for (int i = 0; i < 1000 && w.stats().matched == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  auto m = make();
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < n + kWarmup; ++i) {
    const std::string frame = m.header().frame_id();
    stamp(m.header(), mono_ns(), i);
    m.header().frame_id(frame);
    w.write(m);
    next += period;
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  return 0;
}

// ---- parent: runs the cases as child processes ------------------------------------------------
struct Child {
  pid_t pid = -1;
  FILE* out = nullptr;
};
Child spawn(const std::vector<std::string>& argv) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe");
  Child c;
  c.pid = ::fork();
  if (c.pid == 0) {
    ::dup2(fds[1], 1);
    ::close(fds[0]);
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  c.out = ::fdopen(fds[0], "r");
  return c;
}
std::string read_line(FILE* f) {  // a whole line, however long ("" at end of output)
  char* buf = nullptr;
  std::size_t cap = 0;
  const ssize_t n = ::getline(&buf, &cap, f);
  std::string out = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  std::free(buf);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mesh latency bench: library vs plain Fast DDS, two processes, same QoS"};
  std::string role = "parent", impl = "lib", msg = "small";
  int samples = 150, rounds = 4, domain = 201;
  double rate_hz = 30.0;
  app.add_option("--samples", samples, "measured samples per case and round (after 30 warm-up ones)");
  app.add_option("--rounds", rounds, "rounds; lib and plain alternate which goes first");
  bool rt = false;
  app.add_flag("--rt", rt, "run both processes SCHED_FIFO (root): less noise from other load on the machine");
  app.add_option("--rate-hz", rate_hz, "send rate");
  app.add_option("--domain", domain, "DDS domain id for the bench");
  app.add_option("--role", role, "internal: parent | reader | writer");
  app.add_option("--impl", impl, "internal: lib | plain");
  app.add_option("--msg", msg, "internal: small | image");
  CLI11_PARSE(app, argc, argv);

  // The library resolves the same file the plain pair loads.
  const std::string qos_file = mesh::Participant(lib_config(domain + 1), "bench_probe").qos_file();

  if (role == "reader" || role == "writer") {
    const bool small = msg == "small";
    const std::string topic = small ? "rt/bench/cmd_velocity" : "rt/bench/camera/image";
    const std::string profile = small ? "control" : "sensor";
    const auto kind = small ? mesh::QosKind::control : mesh::QosKind::sensor;
    const std::string_view rel = small ? mesh::topics::cmd_velocity : mesh::topics::camera_image;
    using TW = geometry_msgs::msg::TwistStampedPubSubType;
    using IM = sensor_msgs::msg::ImagePubSubType;
    if (role == "reader") {
      if (impl == "plain") return small ? plain_reader<TW>(domain, qos_file, topic, profile, samples)
                                        : plain_reader<IM>(domain, qos_file, topic, profile, samples);
      return small ? lib_reader<TW>(domain, rel, kind, samples) : lib_reader<IM>(domain, rel, kind, samples);
    }
    if (impl == "plain") {
      return small ? plain_writer<TW>(domain, qos_file, topic, profile, samples, rate_hz, make_twist)
                   : plain_writer<IM>(domain, qos_file, topic, profile, samples, rate_hz, [] { return make_image("bench"); });
    }
    return small ? lib_writer<TW>(domain, rel, kind, samples, rate_hz, make_twist)
                 : lib_writer<IM>(domain, rel, kind, samples, rate_hz, [] { return make_image("bench"); });
  }

  if (rt) {
    sched_param sp{};
    sp.sched_priority = 10;
    if (::sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
      std::perror("mesh_latency_bench: --rt: sched_setscheduler");
      rt = false;
    }
  }
  char self[4096] = {};
  const ssize_t len = ::readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (len <= 0) return 1;
  std::printf("mesh_latency_bench: %d rounds x %d samples at %.0f Hz per case, localhost mode (SHM + UDP loopback), %s, QoS %s\n",
              rounds, samples, rate_hz, rt ? "SCHED_FIFO 10" : "normal scheduling", qos_file.c_str());
  std::map<std::string, std::vector<double>> all;
  const std::vector<std::string> msgs = {"small", "image"};
  for (int round = 0; round < rounds; ++round) {
    for (const std::string& m : msgs) {
      // Alternate the order between rounds so neither implementation always runs first.
      std::vector<std::string> impls = {"lib", "plain"};
      if (round % 2 == 1) std::swap(impls[0], impls[1]);
      for (const std::string& i : impls) {
        std::vector<std::string> base = {self, "--samples", std::to_string(samples), "--rate-hz",
                                         std::to_string(rate_hz), "--domain", std::to_string(domain), "--impl", i,
                                         "--msg", m};
        auto rargs = base;
        rargs.insert(rargs.end(), {"--role", "reader"});
        auto wargs = base;
        wargs.insert(wargs.end(), {"--role", "writer"});
        Child r = spawn(rargs);
        std::string line;
        while ((line = read_line(r.out)).rfind("READY", 0) != 0 && !line.empty()) {
        }
        Child w = spawn(wargs);
        auto& v = all[m + " " + i];
        while (!(line = read_line(r.out)).empty()) {
          if (line.rfind("LAT", 0) != 0) continue;
          std::istringstream ss(line.substr(3));
          double x = 0;
          while (ss >> x) v.push_back(x);
        }
        int st = 0;
        ::waitpid(r.pid, &st, 0);
        ::waitpid(w.pid, &st, 0);
        std::fclose(r.out);
        std::fclose(w.out);
      }
    }
  }
  auto pct = [](std::vector<double> v, double p) {
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5))];
  };
  std::printf("%-34s %8s %12s %12s\n", "case", "n", "median_us", "p99_us");
  for (const std::string& m : msgs) {
    for (const std::string i : {"lib", "plain"}) {
      const auto& v = all[m + " " + i];
      const std::string name = (m == "small" ? "TwistStamped (control)" : "Image 640x360 mono8 (sensor)") +
                               std::string(i == "lib" ? " lib" : " plain");
      std::printf("%-34s %8zu %12.1f %12.1f   max %.1f\n", name.c_str(), v.size(), pct(v, 0.5), pct(v, 0.99),
                  v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end()));
    }
    const auto& l = all[m + " lib"];
    const auto& p = all[m + " plain"];
    std::printf("%-34s %8s %+11.1f%% %+11.1f%%\n", (m + ": library vs plain").c_str(), "",
                100.0 * (pct(l, 0.5) / pct(p, 0.5) - 1.0), 100.0 * (pct(l, 0.99) / pct(p, 0.99) - 1.0));
  }
  std::fflush(stdout);
  return 0;
}
