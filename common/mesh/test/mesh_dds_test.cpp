// Mesh layer over real DDS between real processes (label `mesh`, not `core`).
// Every test uses its own domain id and drone name, so concurrent runs do not talk.

#include <gtest/gtest.h>
#include <iostream>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

#include "child_process.hpp"
#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/testing/dds_domain.hpp"
#include "sample_messages.hpp"

namespace mesh = orcamesh::mesh;
using orcamesh::mesh::testing::ChildProcess;
using orcamesh::mesh::testing::run_shell;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

const std::string kPeer = MESH_TEST_PEER;

// A domain of our own for each test, and a drone name of this process.
int test_domain() {
  return orcamesh::testing::hold_domain_for_the_process();  // no test beside it takes it
}
std::string test_drone() { return "mt" + std::to_string(::getpid()); }

std::vector<std::string> peer_args(const std::string& mode, int domain, const std::string& drone,
                                   std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {kPeer, "--mode", mode, "--domain", std::to_string(domain), "--drone", drone};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

struct TopicLine {
  int valid = -1, rejected = -1, received = -1, marked = -1, lost = -1;
};
// Parses the read-mode summary "topic <t> valid <n> rejected <r> received <c> marked <m> ...".
std::map<std::string, TopicLine> parse_summary(const std::string& out) {
  std::map<std::string, TopicLine> m;
  std::regex re(R"(topic (\S+) valid (\d+) rejected (\d+) received (\d+) marked (\d+) lost (\d+))");
  for (auto it = std::sregex_iterator(out.begin(), out.end(), re); it != std::sregex_iterator(); ++it) {
    m[(*it)[1]] = TopicLine{std::stoi((*it)[2]), std::stoi((*it)[3]), std::stoi((*it)[4]), std::stoi((*it)[5]),
                            std::stoi((*it)[6])};
  }
  return m;
}

double since(Clock::time_point t0, Clock::time_point t) { return std::chrono::duration<double>(t - t0).count(); }

}  // namespace

TEST(MeshDds, LocalhostMode_TwoProcessesExchangeEveryMessageType) {
  const int domain = test_domain();
  const std::string drone = test_drone();
  ChildProcess reader(peer_args("read", domain, drone, {"--duration-s", "15", "--min-samples", "3"}));
  ChildProcess writer(peer_args("write", domain, drone, {"--duration-s", "20", "--rate-hz", "20"}));
  const auto rc = reader.wait(20s);
  ASSERT_TRUE(rc.has_value()) << "reader did not finish:\n" << reader.output();
  EXPECT_EQ(*rc, 0) << reader.output();
  const auto summary = parse_summary(reader.output());
  for (const auto& topic : mesh::testing::exchanged_topics()) {
    ASSERT_TRUE(summary.count(topic)) << topic << " missing in\n" << reader.output();
    EXPECT_GE(summary.at(topic).valid, 3) << topic;
    EXPECT_EQ(summary.at(topic).rejected, 0) << topic;
  }
  writer.signal(SIGTERM);
  const auto wrc = writer.wait(10s);
  ASSERT_TRUE(wrc.has_value()) << "writer ignored SIGTERM";
  EXPECT_EQ(*wrc, 0) << "writer did not exit cleanly on SIGTERM:\n" << writer.output();
}

namespace {
// Asserts from the participant's own announced locator lists: every UDP locator on loopback,
// every other one shared memory, no multicast at all. Returns the number of UDP locators.
void expect_loopback_only(mesh::TransportMode transport, int* udp_metatraffic, int* udp_default) {
  mesh::MeshConfig cfg;
  cfg.domain_id = test_domain();
  cfg.drone = test_drone();
  cfg.transport = transport;
  cfg.stats_period_s = 0;
  mesh::Participant p(cfg, "locator_check");
  const auto l = p.local_locators();
  EXPECT_FALSE(l.metatraffic_unicast.empty());
  EXPECT_FALSE(l.default_unicast.empty());
  EXPECT_TRUE(l.metatraffic_multicast.empty()) << l.metatraffic_multicast.front();
  EXPECT_TRUE(l.default_multicast.empty()) << l.default_multicast.front();
  auto check = [](const std::vector<std::string>& list, int* udp) {
    for (const auto& loc : list) {
      if (loc.rfind("UDPv4:", 0) == 0) {
        ++*udp;
        EXPECT_EQ(loc.rfind("UDPv4:[127.", 0), 0u) << "non-loopback UDP locator " << loc;
      } else {
        EXPECT_EQ(loc.rfind("SHM:", 0), 0u) << "locator of an unexpected transport " << loc;
      }
    }
  };
  *udp_metatraffic = 0;
  *udp_default = 0;
  check(l.metatraffic_unicast, udp_metatraffic);
  check(l.default_unicast, udp_default);
}
}  // namespace

TEST(MeshDds, LocalhostModeShmUdp_ParticipantLocatorsAreLoopbackOrShmAndNoMulticast) {
  int meta = 0, user = 0;
  expect_loopback_only(mesh::TransportMode::shm_udp, &meta, &user);
  EXPECT_GE(meta, 1) << "discovery should run over UDP on loopback";
}

TEST(MeshDds, LocalhostModeUdp_ParticipantLocatorsAreLoopbackAndNoMulticast) {
  int meta = 0, user = 0;
  expect_loopback_only(mesh::TransportMode::udp, &meta, &user);
  EXPECT_GE(meta, 1);
  EXPECT_GE(user, 1) << "user data should run over UDP on loopback";
}

namespace {
// Local addresses of this process's UDP sockets, from /proc/self/fd and /proc/net/udp.
std::vector<std::string> own_udp_local_addresses() {
  std::set<std::string> inodes;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) {
    std::error_code ec;
    const auto target = std::filesystem::read_symlink(e.path(), ec).string();
    if (!ec && target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  std::vector<std::string> out;
  std::ifstream udp("/proc/net/udp");
  std::string line;
  std::getline(udp, line);  // header
  while (std::getline(udp, line)) {
    std::istringstream ss(line);
    std::string sl, local, remote, st, queues, tr, retr, uid, timeout, inode;
    ss >> sl >> local >> remote >> st >> queues >> tr >> retr >> uid >> timeout >> inode;
    if (!inodes.count(inode)) continue;
    const unsigned long ip = std::stoul(local.substr(0, 8), nullptr, 16);  // little-endian hex
    std::ostringstream a;
    a << (ip & 0xff) << '.' << ((ip >> 8) & 0xff) << '.' << ((ip >> 16) & 0xff) << '.' << ((ip >> 24) & 0xff) << ':'
      << std::stoul(local.substr(9), nullptr, 16);
    out.push_back(a.str());
  }
  return out;
}
}  // namespace

TEST(MeshDds, LocalhostMode_EveryUdpSocketOfTheProcessIsBoundToLoopback) {
  ASSERT_TRUE(own_udp_local_addresses().empty()) << "the test process had UDP sockets before the participant";
  mesh::MeshConfig cfg;
  cfg.domain_id = test_domain();
  cfg.drone = test_drone();
  mesh::Participant p(cfg, "socket_check");
  auto w = p.make_writer<geometry_msgs::msg::TwistStampedPubSubType>(mesh::topics::cmd_velocity, mesh::QosKind::control);
  const auto addresses = own_udp_local_addresses();
  ASSERT_FALSE(addresses.empty()) << "no UDP socket found: the check would prove nothing";
  for (const auto& a : addresses) {
    std::cout << "udp socket " << a << "\n";
    EXPECT_EQ(a.rfind("127.0.0.1:", 0), 0u) << "UDP socket bound to " << a << " (0.0.0.0 would receive on every interface)";
  }
}

namespace {
// The test process's own reader on cmd_velocity, recording arrival and event times.
struct EventRecorder {
  std::mutex m;
  std::condition_variable cv;
  std::vector<Clock::time_point> samples, deadline_events, liveliness_lost_events;
  void sample() { std::lock_guard l(m); samples.push_back(Clock::now()); cv.notify_all(); }
  void deadline() { std::lock_guard l(m); deadline_events.push_back(Clock::now()); cv.notify_all(); }
  void liveliness(const mesh::LivelinessChanged& c) {
    std::lock_guard l(m);
    if (c.not_alive_change > 0 || c.alive_change < 0) liveliness_lost_events.push_back(Clock::now());
    cv.notify_all();
  }
  template <class Pred>
  bool wait(std::chrono::milliseconds t, Pred pred) {
    std::unique_lock l(m);
    return cv.wait_for(l, t, [&] { return pred(); });
  }
};

mesh::Reader<geometry_msgs::msg::TwistStampedPubSubType> recording_reader(mesh::Participant& p, EventRecorder& rec,
                                                                          double deadline_s, double lease_s) {
  mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> h;
  h.on_sample = [&rec](const geometry_msgs::msg::TwistStamped&, const mesh::SampleMeta&) { rec.sample(); };
  h.events.on_deadline_missed = [&rec](const mesh::DeadlineMissed&) { rec.deadline(); };
  h.events.on_liveliness_changed = [&rec](const mesh::LivelinessChanged& c) { rec.liveliness(c); };
  mesh::EndpointOptions options;
  options.deadline_s = deadline_s;
  options.liveliness_lease_s = lease_s;
  return p.make_reader<geometry_msgs::msg::TwistStampedPubSubType>(mesh::topics::cmd_velocity, mesh::QosKind::control,
                                                                   std::move(h), options);
}
}  // namespace

TEST(MeshDds, WriterStopsWriting_ReaderDeadlineEventWithinTwoDeadlinePeriods) {
  constexpr double kDeadline = 0.2;  // control reader default
  mesh::MeshConfig cfg;
  cfg.domain_id = test_domain();
  cfg.drone = test_drone();
  cfg.stats_period_s = 0;
  mesh::Participant p(cfg, "deadline_check");
  EventRecorder rec;
  auto reader = recording_reader(p, rec, kDeadline, 0.5);
  ChildProcess writer(peer_args("write", cfg.domain_id, cfg.drone,
                                {"--topics", "cmd_velocity", "--rate-hz", "50", "--write-for-s", "1.5", "--duration-s", "6"}));
  ASSERT_TRUE(writer.wait_for_line("STOPPED_WRITING", 10s)) << writer.output();
  // Wait for the first deadline event after the last sample.
  const bool got = rec.wait(3s, [&] {
    return !rec.samples.empty() && !rec.deadline_events.empty() && rec.deadline_events.back() > rec.samples.back();
  });
  ASSERT_TRUE(got) << "no deadline event after the writer stopped (samples " << rec.samples.size() << ")";
  std::lock_guard l(rec.m);
  ASSERT_GE(rec.samples.size(), 20u) << "the writer's stream should have reached the reader first";
  const auto last = rec.samples.back();
  Clock::time_point first_after{};
  int misses_while_flowing = 0;
  for (auto t : rec.deadline_events) {
    if (t > last && first_after == Clock::time_point{}) first_after = t;
    if (t > rec.samples.front() + 100ms && t < last) ++misses_while_flowing;
  }
  EXPECT_EQ(misses_while_flowing, 0) << "deadline missed while samples arrived at 50 Hz";
  EXPECT_LE(since(last, first_after), 2 * kDeadline) << "deadline event too late";
  EXPECT_GT(since(last, first_after), 0.0);
}

TEST(MeshDds, WriterKilled_ReaderLivelinessEventWithinLeasePlus100ms) {
  constexpr double kLease = 0.5;
  mesh::MeshConfig cfg;
  cfg.domain_id = test_domain();
  cfg.drone = test_drone();
  cfg.stats_period_s = 0;
  cfg.transport = mesh::TransportMode::udp;  // a SIGKILLed process would leave SHM segments behind
  mesh::Participant p(cfg, "liveliness_check");
  EventRecorder rec;
  auto reader = recording_reader(p, rec, 10.0, kLease);
  Clock::time_point killed;
  {
    ChildProcess writer(peer_args("write", cfg.domain_id, cfg.drone,
                                  {"--topics", "cmd_velocity", "--rate-hz", "50", "--duration-s", "20", "--transport", "udp"}));
    ASSERT_TRUE(rec.wait(10s, [&] { return rec.samples.size() >= 10; })) << writer.output();
    {
      std::lock_guard l(rec.m);
      rec.liveliness_lost_events.clear();
    }
    killed = Clock::now();
    writer.signal(SIGKILL);
    ASSERT_TRUE(rec.wait(3s, [&] { return !rec.liveliness_lost_events.empty(); }))
        << "no liveliness event after SIGKILL of the writer";
  }
  std::lock_guard l(rec.m);
  EXPECT_LE(since(killed, rec.liveliness_lost_events.front()), kLease + 0.1);
  EXPECT_GE(reader.stats().liveliness_losses, 1u);
}

TEST(MeshDds, MalformedSamples_CountedAndNeverDelivered) {
  const int domain = test_domain();
  const std::string drone = test_drone();
  ChildProcess reader(peer_args("read", domain, drone, {"--duration-s", "15", "--min-samples", "6"}));
  ChildProcess writer(peer_args("write", domain, drone, {"--duration-s", "20", "--rate-hz", "20", "--malformed-every", "2"}));
  const auto rc = reader.wait(20s);
  ASSERT_TRUE(rc.has_value()) << reader.output();
  EXPECT_NE(*rc, 3) << "a malformed sample reached the service:\n" << reader.output();
  EXPECT_EQ(*rc, 0) << reader.output();
  const auto summary = parse_summary(reader.output());
  for (const auto& topic : mesh::testing::exchanged_topics()) {
    ASSERT_TRUE(summary.count(topic)) << topic;
    const auto& s = summary.at(topic);
    EXPECT_EQ(s.marked, 0) << topic;
    EXPECT_GE(s.rejected, 1) << topic << ": malformed samples not counted";
    EXPECT_EQ(s.received, s.valid + s.rejected) << topic;
  }
}

TEST(MeshDds, ServiceValidateHook_AddsToTheBuiltInCheck_NonFiniteSamplesStillRejectedFirst) {
  // The writer makes every 2nd cmd_velocity sample non-finite (linear.x NaN, marked); the
  // service's own hook rejects sequence numbers divisible by 3. The built-in check must run
  // first: the hook never sees a NaN, and only samples that pass both are delivered.
  mesh::MeshConfig cfg;
  cfg.domain_id = test_domain();
  cfg.drone = test_drone();
  mesh::Participant p(cfg, "validate_hook");
  std::mutex m;
  std::condition_variable cv;
  int hook_calls = 0, hook_saw_non_finite = 0, hook_rejected = 0;
  int delivered = 0, delivered_bad = 0, delivered_hook_rejected = 0;
  auto finite = [](const geometry_msgs::msg::TwistStamped& t) {
    const auto& l = t.twist().linear();
    const auto& a = t.twist().angular();
    return std::isfinite(l.x()) && std::isfinite(l.y()) && std::isfinite(l.z()) && std::isfinite(a.x()) &&
           std::isfinite(a.y()) && std::isfinite(a.z());
  };
  mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> h;
  h.validate = [&](const geometry_msgs::msg::TwistStamped& t) -> std::optional<std::string> {
    std::lock_guard l(m);
    ++hook_calls;
    if (!finite(t)) ++hook_saw_non_finite;
    if (t.header().stamp().sec() % 3 == 0) {
      ++hook_rejected;
      return "service rule: sequence divisible by 3";
    }
    return std::nullopt;
  };
  h.on_sample = [&](const geometry_msgs::msg::TwistStamped& t, const mesh::SampleMeta&) {
    std::lock_guard l(m);
    ++delivered;
    if (!finite(t)) ++delivered_bad;
    if (t.header().stamp().sec() % 3 == 0) ++delivered_hook_rejected;
    cv.notify_all();
  };
  auto reader = p.make_reader<geometry_msgs::msg::TwistStampedPubSubType>(mesh::topics::cmd_velocity,
                                                                          mesh::QosKind::control, std::move(h));
  ChildProcess writer(peer_args("write", cfg.domain_id, cfg.drone,
                                {"--topics", "cmd_velocity", "--rate-hz", "100", "--duration-s", "20",
                                 "--malformed-every", "2"}));
  {
    std::unique_lock l(m);
    ASSERT_TRUE(cv.wait_for(l, 15s, [&] { return delivered >= 30; })) << "only " << delivered << " delivered\n"
                                                                        << writer.output();
  }
  reader = {};  // no handler runs after this: the counters are final
  writer.signal(SIGTERM);
  writer.wait(5s);
  std::lock_guard l(m);
  EXPECT_EQ(hook_saw_non_finite, 0) << "the service hook replaced the built-in check";
  EXPECT_EQ(delivered_bad, 0) << "a non-finite sample reached the service";
  EXPECT_GT(hook_rejected, 0) << "the service hook never rejected: the test would prove nothing";
  EXPECT_EQ(delivered_hook_rejected, 0);
  // Every sample the hook saw was either delivered or rejected by it.
  EXPECT_EQ(hook_calls, delivered + hook_rejected);
}

namespace {
// Two network namespaces joined by a veth pair, removed on destruction (also on failure).
class VethPair {
 public:
  VethPair() {
    const std::string id = std::to_string(::getpid() % 100000);
    ns_a_ = "om_a_" + id;
    ns_b_ = "om_b_" + id;
    const std::string va = "omva" + id, vb = "omvb" + id;
    const int octet = 1 + ::getpid() % 250;
    addr_a_ = "10.231." + std::to_string(octet) + ".1";
    addr_b_ = "10.231." + std::to_string(octet) + ".2";
    cleanup();
    std::string out;
    if (run_shell("ip netns add " + ns_a_ + " 2>&1", &out) != 0) {
      error_ = "cannot create network namespaces (needs root / CAP_SYS_ADMIN): " + out;
      return;
    }
    made_ = true;
    const std::string cmd = "set -e; ip netns add " + ns_b_ + "; ip link add " + va + " type veth peer name " + vb +
                            "; ip link set " + va + " netns " + ns_a_ + "; ip link set " + vb + " netns " + ns_b_ +
                            "; ip -n " + ns_a_ + " addr add " + addr_a_ + "/30 dev " + va + "; ip -n " + ns_b_ +
                            " addr add " + addr_b_ + "/30 dev " + vb + "; ip -n " + ns_a_ + " link set " + va +
                            " up; ip -n " + ns_b_ + " link set " + vb + " up; ip -n " + ns_a_ +
                            " link set lo up; ip -n " + ns_b_ + " link set lo up";
    if (run_shell(cmd + " 2>&1", &out) != 0) error_ = "veth setup failed: " + out;
  }
  ~VethPair() { cleanup(); }
  void cleanup() {
    run_shell("ip netns del " + ns_a_ + " 2>/dev/null; ip netns del " + ns_b_ + " 2>/dev/null; true");
  }
  bool ok() const { return made_ && error_.empty(); }
  const std::string& error() const { return error_; }
  std::vector<std::string> in_a(std::vector<std::string> argv) const { return wrap(ns_a_, std::move(argv)); }
  std::vector<std::string> in_b(std::vector<std::string> argv) const { return wrap(ns_b_, std::move(argv)); }
  const std::string& addr_a() const { return addr_a_; }
  const std::string& addr_b() const { return addr_b_; }

 private:
  static std::vector<std::string> wrap(const std::string& ns, std::vector<std::string> argv) {
    std::vector<std::string> out = {"ip", "netns", "exec", ns};
    out.insert(out.end(), argv.begin(), argv.end());
    return out;
  }
  std::string ns_a_, ns_b_, addr_a_, addr_b_, error_;
  bool made_ = false;
};
}  // namespace

TEST(MeshDds, PeersMode_TwoNetworkNamespacesOverVeth_ExchangeEveryMessageType) {
  VethPair net;
  if (!net.ok()) GTEST_SKIP() << "network namespaces unavailable: " << net.error();
  const int domain = test_domain();
  const std::string drone = test_drone();
  ChildProcess reader(net.in_a(peer_args("read", domain, drone,
                                         {"--duration-s", "20", "--min-samples", "3", "--discovery", "peers", "--peers",
                                          net.addr_b(), "--transport", "udp"})));
  ChildProcess writer(net.in_b(peer_args("write", domain, drone,
                                         {"--duration-s", "25", "--rate-hz", "20", "--discovery", "peers", "--peers",
                                          net.addr_a(), "--transport", "udp", "--image-width", "640", "--image-height",
                                          "360"})));
  const auto rc = reader.wait(25s);
  ASSERT_TRUE(rc.has_value()) << reader.output();
  EXPECT_EQ(*rc, 0) << reader.output() << "\nwriter:\n" << writer.output();
  const auto summary = parse_summary(reader.output());
  for (const auto& topic : mesh::testing::exchanged_topics()) {
    ASSERT_TRUE(summary.count(topic)) << topic << " missing in\n" << reader.output();
    EXPECT_GE(summary.at(topic).valid, 3) << topic;
  }
  writer.signal(SIGTERM);
  const auto wrc = writer.wait(10s);
  ASSERT_TRUE(wrc.has_value());
  EXPECT_EQ(*wrc, 0) << writer.output();
}

TEST(MeshDds, PeersModeUdp_Images640x360At30Hz_NoSampleLost) {
  // With the default 4 MiB socket buffers no image is lost over UDP (with 64 KiB buffers about
  // half of them are: the reader's lost count is what this test watches).
  VethPair net;
  if (!net.ok()) GTEST_SKIP() << "network namespaces unavailable: " << net.error();
  const int domain = test_domain();
  const std::string drone = test_drone();
  const std::vector<std::string> common = {"--topics", "camera/image", "--discovery", "peers", "--transport", "udp"};
  auto rargs = peer_args("read", domain, drone, {"--duration-s", "15", "--min-samples", "90", "--peers", net.addr_b()});
  rargs.insert(rargs.end(), common.begin(), common.end());
  auto wargs = peer_args("write", domain, drone,
                         {"--duration-s", "25", "--rate-hz", "30", "--image-width", "640", "--image-height", "360",
                          "--peers", net.addr_a()});
  wargs.insert(wargs.end(), common.begin(), common.end());
  ChildProcess reader(net.in_a(rargs));
  ChildProcess writer(net.in_b(wargs));
  const auto rc = reader.wait(20s);
  ASSERT_TRUE(rc.has_value()) << reader.output();
  EXPECT_EQ(*rc, 0) << reader.output();
  const auto summary = parse_summary(reader.output());
  ASSERT_TRUE(summary.count("camera/image")) << reader.output();
  EXPECT_GE(summary.at("camera/image").valid, 90);
  EXPECT_EQ(summary.at("camera/image").lost, 0) << reader.output();
}

TEST(MeshDds, CleanExitOnSigterm_LeavesNoSharedMemorySegments) {
  // Both peers run in a private mount namespace with its own empty /dev/shm, so other
  // processes of the machine cannot disturb the count; it lists /dev/shm after both exited.
  const int domain = test_domain();
  const std::string drone = test_drone();
  const std::string args = " --domain " + std::to_string(domain) + " --drone " + drone;
  const std::string script =
      "mount -t tmpfs orcamesh_test_shm /dev/shm || exit 77; " + kPeer + " --mode read --duration-s 15 --min-samples 3" +
      args + " > /dev/null & R=$!; " + kPeer + " --mode write --duration-s 20" + args +
      " > /dev/null & W=$!; wait $R; RC=$?; echo during: $(ls /dev/shm | wc -l); kill -TERM $W; wait $W; WRC=$?; "
      "echo reader_rc: $RC; echo writer_rc: $WRC; echo left: $(ls /dev/shm | wc -l); ls /dev/shm";
  std::string out;
  const int rc = run_shell("unshare --mount --propagation private /bin/sh -c '" + script + "' 2>&1", &out);
  if (rc == 77 || out.find("unshare failed") != std::string::npos || out.find("Operation not permitted") != std::string::npos) {
    GTEST_SKIP() << "private mount namespace unavailable: " << out;
  }
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("reader_rc: 0"), std::string::npos) << out;
  EXPECT_NE(out.find("writer_rc: 0"), std::string::npos) << out;
  EXPECT_EQ(out.find("during: 0"), std::string::npos) << "SHM was not used at all, the check would be empty:\n" << out;
  EXPECT_NE(out.find("left: 0"), std::string::npos) << "segments left behind:\n" << out;
}

TEST(MeshDds, DiscoveryObserver_SeesPeerProcessWithNameHostAndItsWritersTopicsAndTypes) {
  mesh::MeshConfig cfg;
  cfg.domain_id = test_domain();
  cfg.drone = test_drone();
  cfg.stats_period_s = 0;
  mesh::Participant p(cfg, "observer");
  ChildProcess writer(peer_args("write", cfg.domain_id, cfg.drone, {"--duration-s", "20", "--topics", "odometry,mocap"}));
  const std::string odom = "rt/" + cfg.drone + "/odometry";
  mesh::DiscoveryGraph g;
  bool found = false;
  for (int i = 0; i < 100 && !found; ++i) {
    g = p.discovery().snapshot();
    int seen = 0;
    for (const auto& e : g.endpoints) {
      if (e.is_writer && e.topic == odom && e.type == "nav_msgs::msg::dds_::Odometry_") ++seen;
      if (e.is_writer && e.topic == "rt/world/mocap" && e.type == "orcamesh_msgs::msg::dds_::MocapFrame_" && e.reliable) ++seen;
    }
    found = seen == 2;
    if (!found) std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(found) << "writers of the peer not discovered";
  bool peer_seen = false;
  for (const auto& q : g.participants) {
    if (q.name == cfg.drone + "/test_writer") {
      peer_seen = true;
      EXPECT_FALSE(q.local);
      EXPECT_EQ(q.drone, cfg.drone);
      char host[256] = {};
      ::gethostname(host, sizeof(host) - 1);
      EXPECT_EQ(q.host, host);
      EXPECT_FALSE(q.metatraffic_locators.empty());
    }
  }
  EXPECT_TRUE(peer_seen);
  writer.signal(SIGTERM);
  ASSERT_TRUE(writer.wait(10s).has_value());
  // A clean exit is announced: the participant and its endpoints leave the graph.
  bool gone = false;
  for (int i = 0; i < 100 && !gone; ++i) {
    gone = true;
    for (const auto& e : p.discovery().snapshot().endpoints) gone = gone && e.topic != odom;
    if (!gone) std::this_thread::sleep_for(50ms);
  }
  EXPECT_TRUE(gone) << "endpoints of a participant that left are still listed";
}

TEST(MeshDds, MeshStats_PublishedPeriodicallyWithEndpointCounters) {
  mesh::MeshConfig cfg;
  cfg.domain_id = test_domain();
  cfg.drone = test_drone();
  cfg.stats_period_s = 0.2;
  mesh::Participant reporting(cfg, "reporting");
  auto w = reporting.make_writer<geometry_msgs::msg::TwistStampedPubSubType>(mesh::topics::cmd_velocity, mesh::QosKind::control);
  for (int i = 1; i <= 5; ++i) w.write(mesh::testing::twist(i));
  auto cfg2 = cfg;
  cfg2.stats_period_s = 0;
  mesh::Participant monitor(cfg2, "monitor");
  std::mutex m;
  std::condition_variable cv;
  std::optional<orcamesh_msgs::msg::MeshStats> last;
  mesh::ReaderHandlers<orcamesh_msgs::msg::MeshStats> h;
  h.on_sample = [&](const orcamesh_msgs::msg::MeshStats& s, const mesh::SampleMeta&) {
    if (s.participant() != cfg.drone + "/reporting") return;
    std::lock_guard l(m);
    last = s;
    cv.notify_all();
  };
  auto r = monitor.make_reader<orcamesh_msgs::msg::MeshStatsPubSubType>(mesh::topics::mesh_stats, mesh::QosKind::status, h);
  std::unique_lock l(m);
  ASSERT_TRUE(cv.wait_for(l, 5s, [&] { return last.has_value(); })) << "no mesh stats received";
  bool cmd_found = false;
  for (const auto& e : last->endpoints()) {
    if (e.topic() == "rt/" + cfg.drone + "/cmd_velocity") {
      cmd_found = true;
      EXPECT_TRUE(e.is_writer());
      EXPECT_EQ(e.sent(), 5u);
    }
  }
  EXPECT_TRUE(cmd_found);
}

namespace {
// A network namespace of the test's own with only loopback up, removed on destruction: for
// tools that use Fast DDS defaults (the discovery server) and must not see any other interface.
class LoopbackNamespace {
 public:
  explicit LoopbackNamespace(const std::string& prefix) : name_(prefix + std::to_string(::getpid() % 100000)) {
    std::string out;
    remove();
    if (run_shell("ip netns add " + name_ + " 2>&1 && ip -n " + name_ + " link set lo up 2>&1", &out) != 0) {
      error_ = "network namespaces unavailable (needs root / CAP_SYS_ADMIN): " + out;
      remove();
    }
  }
  ~LoopbackNamespace() { remove(); }
  LoopbackNamespace(const LoopbackNamespace&) = delete;
  LoopbackNamespace& operator=(const LoopbackNamespace&) = delete;
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  std::vector<std::string> exec(std::vector<std::string> argv) const {
    std::vector<std::string> a = {"ip", "netns", "exec", name_};
    a.insert(a.end(), argv.begin(), argv.end());
    return a;
  }

 private:
  void remove() const { run_shell("ip netns del " + name_ + " 2>/dev/null; true"); }
  std::string name_;
  std::string error_;
};
}  // namespace

TEST(MeshDds, ServerMode_TwoClientsOfADiscoveryServerExchangeEveryMessageType) {
  // The discovery server tool uses Fast DDS defaults beyond its listening address, so the whole
  // test runs inside a network namespace of its own with only loopback up.
  const LoopbackNamespace ns("om_s_");
  if (!ns.ok()) GTEST_SKIP() << ns.error();
  auto in_ns = [&](std::vector<std::string> argv) { return ns.exec(std::move(argv)); };
  const int port = 12000 + ::getpid() % 5000;
  const std::string server_addr = "127.0.0.1:" + std::to_string(port);
  {
    // The server binary itself (the `fastdds discovery` wrapper does not pass SIGTERM on).
    ChildProcess server(in_ns({"fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", std::to_string(port)}));
    const int domain = test_domain();
    const std::string drone = test_drone();
    const std::vector<std::string> mode = {"--discovery", "server", "--discovery-server", server_addr, "--transport",
                                           "udp"};
    auto rargs = peer_args("read", domain, drone, {"--duration-s", "15", "--min-samples", "3"});
    rargs.insert(rargs.end(), mode.begin(), mode.end());
    auto wargs = peer_args("write", domain, drone, {"--duration-s", "20"});
    wargs.insert(wargs.end(), mode.begin(), mode.end());
    ChildProcess reader(in_ns(rargs));
    ChildProcess writer(in_ns(wargs));
    const auto rc = reader.wait(20s);
    ASSERT_TRUE(rc.has_value()) << reader.output();
    EXPECT_EQ(*rc, 0) << reader.output() << "\nwriter:\n" << writer.output() << "\nserver:\n" << server.output();
    const auto summary = parse_summary(reader.output());
    for (const auto& topic : mesh::testing::exchanged_topics()) {
      ASSERT_TRUE(summary.count(topic)) << topic;
      EXPECT_GE(summary.at(topic).valid, 3) << topic;
    }
    writer.signal(SIGTERM);
    EXPECT_TRUE(writer.wait(10s).has_value());
    server.signal(SIGTERM);
    server.wait(5s);
  }
}

TEST(MeshDds, ServerMode_SuperClientSeesEndpointsOfTwoOrdinaryClients_PlainClientSeesNone) {
  // A plain discovery-server CLIENT is only told of endpoints matching its own; a SUPER_CLIENT
  // (MeshConfig::discovery_super_client, --super-client; what orcamesh_monitor uses) of all.
  // Two ordinary clients (a writer and a reader of odometry); two observers without endpoints
  // of their own (but their mesh/stats writer, which nobody reads): the super client must list
  // both clients' odometry endpoints, the plain one must list neither within the same wait
  // (the negative control that shows the option is what makes the difference).
  const LoopbackNamespace ns("om_sc_");
  if (!ns.ok()) GTEST_SKIP() << ns.error();
  auto in_ns = [&](std::vector<std::string> argv) { return ns.exec(std::move(argv)); };
  const int port = 17000 + ::getpid() % 5000;
  const std::string server_addr = "127.0.0.1:" + std::to_string(port);
  ChildProcess server(in_ns({"fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", std::to_string(port)}));
  const int domain = test_domain();
  const std::string drone = test_drone();
  const std::vector<std::string> mode = {"--discovery", "server", "--discovery-server", server_addr, "--transport", "udp"};
  auto with_mode = [&](std::vector<std::string> a, std::vector<std::string> extra = {}) {
    a.insert(a.end(), mode.begin(), mode.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return in_ns(a);
  };
  ChildProcess writer(with_mode(peer_args("write", domain, drone, {"--duration-s", "40", "--topics", "odometry"})));
  ChildProcess reader(with_mode(peer_args("read", domain, drone, {"--duration-s", "40", "--topics", "odometry", "--min-samples", "1000000"})));
  ChildProcess super_obs(with_mode(peer_args("observe", domain, drone, {"--duration-s", "15", "--expect", "odometry"}), {"--super-client"}));
  const auto super_rc = super_obs.wait(25s);
  ASSERT_TRUE(super_rc.has_value()) << super_obs.output();
  EXPECT_EQ(*super_rc, 0) << super_obs.output() << "\nserver:\n" << server.output();
  const std::string odom = "rt/" + drone + "/odometry";
  EXPECT_NE(super_obs.output().find("endpoint writer " + odom + " " + drone + "/test_writer"), std::string::npos)
      << super_obs.output();
  EXPECT_NE(super_obs.output().find("endpoint reader " + odom + " " + drone + "/test_reader"), std::string::npos)
      << super_obs.output();
  // The same wait for a plain client, started after the super client has seen everything.
  ChildProcess plain_obs(with_mode(peer_args("observe", domain, drone, {"--duration-s", "5", "--expect", "odometry"})));
  const auto plain_rc = plain_obs.wait(20s);
  ASSERT_TRUE(plain_rc.has_value()) << plain_obs.output();
  EXPECT_EQ(*plain_rc, 2) << plain_obs.output();
  EXPECT_EQ(plain_obs.output().find("endpoint writer " + odom), std::string::npos) << plain_obs.output();
  EXPECT_EQ(plain_obs.output().find("endpoint reader " + odom), std::string::npos) << plain_obs.output();
  reader.signal(SIGTERM);
  writer.signal(SIGTERM);
  EXPECT_TRUE(reader.wait(10s).has_value());
  EXPECT_TRUE(writer.wait(10s).has_value());
  server.signal(SIGTERM);
  server.wait(5s);
}

TEST(MeshDds, ReaderDestroyedWhileSamplesArrive_NoHandlerRunsAfterItsDestructor) {
  mesh::MeshConfig cfg;
  cfg.domain_id = test_domain();
  cfg.drone = test_drone();
  cfg.stats_period_s = 0.05;  // the stats thread briefly holds endpoints too
  mesh::Participant p(cfg, "lifetime");
  ChildProcess writer(peer_args("write", cfg.domain_id, cfg.drone, {"--topics", "cmd_velocity", "--rate-hz", "500", "--duration-s", "20"}));
  std::atomic<int> after_destruction{0};
  std::atomic<int> delivered{0};
  for (int round = 0; round < 20; ++round) {
    auto destroyed = std::make_shared<std::atomic<bool>>(false);
    {
      mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> h;
      h.on_sample = [destroyed, &after_destruction, &delivered](const geometry_msgs::msg::TwistStamped&,
                                                                const mesh::SampleMeta&) {
        if (destroyed->load()) after_destruction.fetch_add(1);
        delivered.fetch_add(1);
      };
      auto r = p.make_reader<geometry_msgs::msg::TwistStampedPubSubType>(mesh::topics::cmd_velocity,
                                                                         mesh::QosKind::control, std::move(h));
      std::this_thread::sleep_for(round == 0 ? 1500ms : 50ms);
    }
    destroyed->store(true);
  }
  std::this_thread::sleep_for(200ms);
  EXPECT_GT(delivered.load(), 0) << "no sample ever arrived: the test would prove nothing";
  EXPECT_EQ(after_destruction.load(), 0);
}
