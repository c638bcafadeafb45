// The mesh library's value code: topic names, configuration (YAML + command line), time
// stamps, validation of every message type, hand-over helpers, shutdown signal, and the
// errors a Participant raises. No traffic between processes (that is mesh_dds_test).

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/testing/dds_domain.hpp"
#include "orcamesh/testing/scratch_dir.hpp"
#include "sample_messages.hpp"

namespace mesh = orcamesh::mesh;
namespace t = orcamesh::mesh::testing;
using namespace std::chrono_literals;

namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::filesystem::path temp_file(const std::string& name, const std::string& text) {
  static const orcamesh::testing::ScratchDir scratch("orcamesh_mesh_unit");  // removed at exit
  const std::filesystem::path& dir = scratch.path();
  auto p = dir / name;
  std::ofstream(p) << text;
  return p;
}
}  // namespace

// ---- topics ------------------------------------------------------------------------------------
TEST(Topics, ValidNamespaceAndTopic_GiveRosStyleName) {
  EXPECT_EQ(mesh::topics::name("drone1", mesh::topics::camera_image), "rt/drone1/camera/image");
  EXPECT_EQ(mesh::topics::name(mesh::topics::world, mesh::topics::mocap), "rt/world/mocap");
}

TEST(Topics, InvalidNamespaceOrTopic_Throw) {
  EXPECT_THROW(mesh::topics::name("Drone1", "odometry"), std::invalid_argument);
  EXPECT_THROW(mesh::topics::name("1drone", "odometry"), std::invalid_argument);
  EXPECT_THROW(mesh::topics::name("drone1", "/odometry"), std::invalid_argument);
  EXPECT_THROW(mesh::topics::name("drone1", "camera//image"), std::invalid_argument);
  EXPECT_THROW(mesh::topics::name("drone1", ""), std::invalid_argument);
}

TEST(Topics, Split_InvertsNameAndRejectsForeignTopics) {
  std::string ns, topic;
  ASSERT_TRUE(mesh::topics::split("rt/drone2/avoidance/status", ns, topic));
  EXPECT_EQ(ns, "drone2");
  EXPECT_EQ(topic, "avoidance/status");
  EXPECT_FALSE(mesh::topics::split("rq/drone2/x", ns, topic));
  EXPECT_FALSE(mesh::topics::split("rt/drone2", ns, topic));
}

// ---- configuration -------------------------------------------------------------------------
TEST(MeshConfig, Defaults_AreLocalhostShmUdpAndValid) {
  mesh::MeshConfig c;
  EXPECT_EQ(c.discovery, mesh::DiscoveryMode::localhost);
  EXPECT_EQ(c.transport, mesh::TransportMode::shm_udp);
  EXPECT_NO_THROW(c.validate());
  // 640x360 mono8 = 230400 bytes: the defaults hold many frames.
  EXPECT_GE(c.shm_segment_bytes, 10u * 230400u);
  EXPECT_GE(c.socket_buffer_bytes, 10u * 230400u);
}

TEST(MeshConfig, PeersModeWithoutPeers_ThrowsNamingPeers) {
  mesh::MeshConfig c;
  c.discovery = mesh::DiscoveryMode::peers;
  try {
    c.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mesh.peers"), std::string::npos) << e.what();
  }
  c.peers = {"10.0.0.2", "10.0.0.3:7410"};
  EXPECT_NO_THROW(c.validate());
  c.peers = {"10.0.0.300"};
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(MeshConfig, ServerModeNeedsAddressWithPort) {
  mesh::MeshConfig c;
  c.discovery = mesh::DiscoveryMode::server;
  c.discovery_server = "127.0.0.1";
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c.discovery_server = "127.0.0.1:11811;10.1.1.1:11812";
  EXPECT_NO_THROW(c.validate());
}

TEST(MeshConfig, OutOfRangeNumbers_Throw) {
  mesh::MeshConfig c;
  c.domain_id = 233;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.shm_segment_bytes = 1000;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.stats_period_s = kNaN;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(MeshConfigYaml, FullSection_IsReadAndRelativeQosFileResolvedAgainstTheFile) {
  const auto path = temp_file("full.yaml",
                              "mesh:\n  domain_id: 7\n  drone: drone2\n  discovery: peers\n  peers: [10.0.0.2, "
                              "'10.0.0.3:7410']\n  transport: udp\n  interfaces: [10.0.0.1]\n  qos_file: qos.xml\n"
                              "  socket_buffer_bytes: 8388608\n  stats_period_s: 0.5\n");
  const auto root = orcamesh::config::Node::load_file(path.string());
  const auto c = mesh::mesh_config_from_yaml(root.child("mesh"));
  EXPECT_EQ(c.domain_id, 7);
  EXPECT_EQ(c.drone, "drone2");
  EXPECT_EQ(c.discovery, mesh::DiscoveryMode::peers);
  ASSERT_EQ(c.peers.size(), 2u);
  EXPECT_EQ(c.peers[1], "10.0.0.3:7410");
  EXPECT_EQ(c.transport, mesh::TransportMode::udp);
  EXPECT_EQ(c.interfaces, std::vector<std::string>{"10.0.0.1"});
  EXPECT_EQ(c.qos_file, (path.parent_path() / "qos.xml").string());
  EXPECT_EQ(c.socket_buffer_bytes, 8388608u);
  EXPECT_DOUBLE_EQ(c.stats_period_s, 0.5);
}

TEST(MeshConfigYaml, UnknownKey_ThrowsNamingIt) {
  const auto root = orcamesh::config::Node::parse("mesh:\n  domian_id: 3\n", "typo.yaml");
  try {
    mesh::mesh_config_from_yaml(root.child("mesh"));
    FAIL() << "no exception";
  } catch (const orcamesh::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("domian_id"), std::string::npos) << e.what();
  }
}

TEST(MeshConfigYaml, BadDiscoveryMode_ThrowsNamingTheKey) {
  const auto root = orcamesh::config::Node::parse("mesh:\n  discovery: multicast\n", "bad.yaml");
  try {
    mesh::mesh_config_from_yaml(root.child("mesh"));
    FAIL() << "no exception";
  } catch (const orcamesh::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mesh.discovery"), std::string::npos) << e.what();
  }
}

TEST(MeshConfigYaml, NonIntegerDomainIdOrByteCount_ThrowsNamingTheKeyInsteadOfTruncating) {
  for (const std::string key : {"domain_id", "socket_buffer_bytes", "shm_segment_bytes", "max_participants_per_host"}) {
    const std::string value = key == "domain_id" ? "3.7" : key == "max_participants_per_host" ? "12.5" : "4194304.5";
    const auto root = orcamesh::config::Node::parse("mesh:\n  " + key + ": " + value + "\n", "frac.yaml");
    try {
      const auto c = mesh::mesh_config_from_yaml(root.child("mesh"));
      FAIL() << key << ": " << value << " accepted (domain_id read as " << c.domain_id << ")";
    } catch (const orcamesh::config::ConfigError& e) {
      EXPECT_EQ(e.key(), "mesh." + key) << e.what();
      EXPECT_NE(std::string(e.what()).find(value), std::string::npos) << e.what();
    }
  }
  const auto ok = orcamesh::config::Node::parse("mesh:\n  domain_id: 3\n", "int.yaml");
  EXPECT_EQ(mesh::mesh_config_from_yaml(ok.child("mesh")).domain_id, 3);
}

TEST(MeshOptions, NonIntegerDomainOnTheCommandLine_IsAParseError) {
  CLI::App app{"test"};
  mesh::MeshOptions options;
  options.add_to(app);
  std::vector<std::string> args = {"prog", "--domain", "3.7"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  EXPECT_THROW(app.parse(static_cast<int>(argv.size()), argv.data()), CLI::ParseError);
}

TEST(MeshOptions, CommandLineOverridesTheFile) {
  const auto path = temp_file("cli.yaml", "mesh:\n  domain_id: 7\n  drone: drone2\n  transport: udp\nservice:\n  x: 1\n");
  CLI::App app{"test"};
  mesh::MeshOptions options;
  options.add_to(app);
  std::vector<std::string> args = {"prog", "--config", path.string(), "--domain", "9", "--discovery", "peers",
                                   "--peers", "10.0.0.2,10.0.0.3", "--insecure"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  app.parse(static_cast<int>(argv.size()), argv.data());
  const auto c = options.resolve();
  EXPECT_EQ(c.domain_id, 9);                          // command line
  EXPECT_EQ(c.drone, "drone2");                       // file
  EXPECT_EQ(c.transport, mesh::TransportMode::udp);   // file
  EXPECT_EQ(c.discovery, mesh::DiscoveryMode::peers); // command line
  EXPECT_EQ(c.peers, (std::vector<std::string>{"10.0.0.2", "10.0.0.3"}));
  ASSERT_TRUE(options.config_file().has_value());
  EXPECT_EQ(options.config_file()->child("service").get<int>("x"), 1);
  EXPECT_NO_THROW(options.config_file()->reject_unknown_keys());
}

TEST(MeshConfigYaml, DiscoverySuperClient_DefaultsFalseAndIsRead_BadValueNamesTheKey) {
  EXPECT_FALSE(mesh::MeshConfig{}.discovery_super_client);
  const auto root = orcamesh::config::Node::parse(
      "mesh:\n  discovery: server\n  discovery_server: '127.0.0.1:11811'\n  discovery_super_client: true\n", "sc.yaml");
  EXPECT_TRUE(mesh::mesh_config_from_yaml(root.child("mesh")).discovery_super_client);
  const auto bad = orcamesh::config::Node::parse("mesh:\n  discovery_super_client: sometimes\n", "bad.yaml");
  try {
    mesh::mesh_config_from_yaml(bad.child("mesh"));
    FAIL() << "no exception";
  } catch (const orcamesh::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("discovery_super_client"), std::string::npos) << e.what();
  }
}

TEST(MeshOptions, SuperClientFlag_SetsDiscoverySuperClient) {
  CLI::App app{"test"};
  mesh::MeshOptions options;
  options.add_to(app);
  std::vector<std::string> args = {"prog", "--discovery", "server", "--discovery-server", "127.0.0.1:11811",
                                   "--super-client", "--insecure"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  app.parse(static_cast<int>(argv.size()), argv.data());
  const auto c = options.resolve();
  EXPECT_EQ(c.discovery, mesh::DiscoveryMode::server);
  EXPECT_TRUE(c.discovery_super_client);
}

TEST(MeshOptions, NoOptions_GiveDefaults) {
  CLI::App app{"test"};
  mesh::MeshOptions options;
  options.add_to(app);
  std::vector<std::string> args = {"prog", "--insecure"};  // security: security_dds_test
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  app.parse(static_cast<int>(argv.size()), argv.data());
  const auto c = options.resolve();
  EXPECT_EQ(c.discovery, mesh::DiscoveryMode::localhost);
  EXPECT_FALSE(c.discovery_super_client);
  EXPECT_FALSE(options.config_file().has_value());
}

// ---- time ------------------------------------------------------------------------------------
TEST(Time, SecondsRoundTripToTheNanosecond) {
  const auto t1 = mesh::from_seconds(12.25);
  EXPECT_EQ(t1.sec(), 12);
  EXPECT_EQ(t1.nanosec(), 250000000u);
  EXPECT_DOUBLE_EQ(mesh::to_seconds(t1), 12.25);
  const auto t2 = mesh::from_seconds(3.9999999999);  // rounds up across the second
  EXPECT_EQ(t2.sec(), 4);
  EXPECT_EQ(t2.nanosec(), 0u);
}

TEST(Time, NonFiniteOrNegative_Throws) {
  EXPECT_THROW(mesh::from_seconds(kNaN), std::invalid_argument);
  EXPECT_THROW(mesh::from_seconds(-1.0), std::invalid_argument);
  EXPECT_THROW(mesh::from_seconds(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(Time, ReceivePaths_NeitherConversionThrowsOnAnyStamp) {
  builtin_interfaces::msg::Time top;
  top.sec(std::numeric_limits<std::int32_t>::max());
  top.nanosec(999999999u);
  EXPECT_EQ(mesh::to_seconds(top), 2147483648.0);
  EXPECT_FALSE(mesh::try_from_seconds(mesh::to_seconds(top)).has_value());
  EXPECT_FALSE(mesh::try_from_seconds(kNaN).has_value());
  EXPECT_FALSE(mesh::try_from_seconds(-1e300).has_value());
  EXPECT_EQ(mesh::try_from_seconds(12.25)->nanosec(), 250000000u);
}

// ---- validation --------------------------------------------------------------------------------
class Validation : public ::testing::Test {
 protected:
  mesh::ValidationContext ctx{"drone1"};
};

TEST_F(Validation, WellFormedSamplesOfEveryType_Pass) {
  EXPECT_EQ(mesh::check(t::image("drone1", 1), ctx), std::nullopt);
  EXPECT_EQ(mesh::check(t::camera_info("drone1", 1), ctx), std::nullopt);
  EXPECT_EQ(mesh::check(t::odometry("drone1", 1), ctx), std::nullopt);
  EXPECT_EQ(mesh::check(t::detections("drone1", 1, 0), ctx), std::nullopt);
  EXPECT_EQ(mesh::check(t::detections("drone1", 1, 3), ctx), std::nullopt);
  EXPECT_EQ(mesh::check(t::relative_states("drone1", 1), ctx), std::nullopt);
  EXPECT_EQ(mesh::check(t::twist(1), ctx), std::nullopt);
  EXPECT_EQ(mesh::check(t::avoidance_status("drone1", 1), ctx), std::nullopt);
  EXPECT_EQ(mesh::check(t::mocap(1), mesh::ValidationContext{"world"}), std::nullopt);
}

TEST_F(Validation, ImageWithWrongSizeEncodingOrFrame_Rejected) {
  auto m = t::image("drone1", 1);
  m.data().pop_back();
  EXPECT_NE(mesh::check(m, ctx), std::nullopt);
  m = t::image("drone1", 1);
  m.step(m.width() - 1);
  EXPECT_NE(mesh::check(m, ctx), std::nullopt);
  m = t::image("drone1", 1);
  m.encoding("yuv422_weird");
  EXPECT_NE(mesh::check(m, ctx), std::nullopt);
  m = t::image("drone2", 1);  // another drone's frame on drone1's topic
  EXPECT_NE(mesh::check(m, ctx), std::nullopt);
}

TEST_F(Validation, CameraInfoWithNanOrWrongDistortionCount_Rejected) {
  auto m = t::camera_info("drone1", 1);
  m.k()[2] = kNaN;
  EXPECT_NE(mesh::check(m, ctx), std::nullopt);
  m = t::camera_info("drone1", 1);
  m.d().pop_back();
  EXPECT_NE(mesh::check(m, ctx), std::nullopt);
}

TEST_F(Validation, OdometryWithNanNonUnitQuaternionOrUnknownFrame_Rejected) {
  auto m = t::odometry("drone1", 1);
  m.twist().twist().linear().x(kNaN);
  EXPECT_NE(mesh::check(m, ctx), std::nullopt);
  m = t::odometry("drone1", 1);
  m.pose().pose().orientation().w(0.5);
  EXPECT_NE(mesh::check(m, ctx), std::nullopt);
  m = t::odometry("drone1", 1);
  m.child_frame_id("drone1/base_footprint");
  EXPECT_NE(mesh::check(m, ctx), std::nullopt);
  m = t::odometry("drone1", 1);
  m.header().stamp().nanosec(1000000000u);
  EXPECT_NE(mesh::check(m, ctx), std::nullopt);
}

TEST_F(Validation, TwistWithInfinityOrNonWorldFrame_Rejected) {
  auto m = t::twist(1);
  m.twist().linear().z(std::numeric_limits<double>::infinity());
  EXPECT_NE(mesh::check(m, ctx), std::nullopt);
  m = t::twist(1);
  m.header().frame_id("drone1/base_link");
  EXPECT_NE(mesh::check(m, ctx), std::nullopt);
}

TEST_F(Validation, DetectionsRelativeStatesStatusMocapDefects_Rejected) {
  auto d = t::detections("drone1", 1, 2);
  d.detections()[1].distance_m(0.0);
  EXPECT_NE(mesh::check(d, ctx), std::nullopt);
  d = t::detections("drone1", 1, 1);
  d.drone("drone2");
  EXPECT_NE(mesh::check(d, ctx), std::nullopt);
  auto r = t::relative_states("drone1", 1);
  r.states()[0].covariance()[14] = -0.1;  // a diagonal element
  EXPECT_NE(mesh::check(r, ctx), std::nullopt);
  r = t::relative_states("drone1", 1);
  r.states()[0].age_s(-1.0);
  EXPECT_NE(mesh::check(r, ctx), std::nullopt);
  auto s = t::avoidance_status("drone1", 1);
  s.mode(42);
  EXPECT_NE(mesh::check(s, ctx), std::nullopt);
  s = t::avoidance_status("drone1", 1);
  s.neighbours()[0].plane_normal().y(2.0);
  EXPECT_NE(mesh::check(s, ctx), std::nullopt);
  auto m = t::mocap(1);
  m.bodies()[1].name("Drone 2");
  EXPECT_NE(mesh::check(m, mesh::ValidationContext{"world"}), std::nullopt);
}

// ---- reception -------------------------------------------------------------------------------
TEST(StampGuard, StampsWithinTheBoundsPass_AheadOlderOrTheLargestStampAreRefusedWithTheReason) {
  double now = 1000.0;
  auto guard = mesh::stamp_guard<geometry_msgs::msg::TwistStamped>(0.5, 1.0, [&now] { return now; });
  auto at = [](double s) {
    auto m = t::twist(1);
    m.header().stamp(mesh::from_seconds(s));
    return m;
  };
  EXPECT_EQ(guard(at(1000.4)), std::nullopt);
  EXPECT_EQ(guard(at(999.1)), std::nullopt);
  ASSERT_NE(guard(at(1060.0)), std::nullopt);
  EXPECT_NE(guard(at(1060.0))->find("ahead"), std::string::npos) << *guard(at(1060.0));
  ASSERT_NE(guard(at(998.0)), std::nullopt);
  EXPECT_NE(guard(at(998.0))->find("behind"), std::string::npos);
  auto far = t::twist(1);
  far.header().stamp().sec(std::numeric_limits<std::int32_t>::max());
  far.header().stamp().nanosec(999999999u);
  EXPECT_NE(guard(far), std::nullopt);
  now = 1060.0;  // the guard reads the receiver's clock at each call
  EXPECT_EQ(guard(at(1060.0)), std::nullopt);
}

TEST(StampGuard, WithoutAnAgeBoundOldStampsPass_BadBoundsThrow) {
  auto guard = mesh::stamp_guard<geometry_msgs::msg::TwistStamped>(0.5, std::numeric_limits<double>::infinity(),
                                                                  [] { return 1000.0; });
  auto old = t::twist(1);
  old.header().stamp(mesh::from_seconds(1.0));
  EXPECT_EQ(guard(old), std::nullopt);
  EXPECT_THROW(mesh::stamp_guard<geometry_msgs::msg::TwistStamped>(kNaN), std::invalid_argument);
  EXPECT_THROW(mesh::stamp_guard<geometry_msgs::msg::TwistStamped>(-1.0), std::invalid_argument);
  EXPECT_THROW(mesh::stamp_guard<geometry_msgs::msg::TwistStamped>(0.5, kNaN), std::invalid_argument);
}

TEST(RejectedSamples, SumsTheReadersRefusalsOnly) {
  std::vector<mesh::EndpointStats> e(3);
  e[0].rejected = 4;
  e[1].rejected = 7;
  e[2].is_writer = true;
  e[2].rejected = 100;  // never set for a writer; not counted if it were
  EXPECT_EQ(mesh::rejected_samples(e), 11u);
  EXPECT_EQ(mesh::rejected_samples({}), 0u);
}

// ---- hand-over -------------------------------------------------------------------------------
TEST(Latest, KeepsOnlyTheNewestAndCountsOverwrites) {
  mesh::Latest<int> slot;
  slot.put(1);
  slot.put(2);
  EXPECT_EQ(slot.overwritten(), 1u);
  EXPECT_EQ(slot.try_take(), 2);
  EXPECT_EQ(slot.try_take(), std::nullopt);
}

// exchange: no copy of the value's storage on the way in, the caller gets back the replaced
// unread value, the worker's given-back storage, or an empty value.
TEST(Latest, ExchangeHandsOverStorageAndRecyclesWhatTheWorkerGivesBack) {
  mesh::Latest<std::vector<int>> slot;
  std::vector<int> frame(1000, 7);
  const int* pixels = frame.data();
  slot.exchange(frame);
  EXPECT_TRUE(frame.empty()) << "nothing given back yet: an empty buffer";
  std::optional<std::vector<int>> got = slot.try_take();
  ASSERT_TRUE(got);
  EXPECT_EQ(got->data(), pixels) << "the same storage, not a copy";
  EXPECT_EQ(got->size(), 1000u);
  slot.give_back(std::move(*got));
  std::vector<int> next(1000, 8);
  slot.exchange(next);
  EXPECT_EQ(next.data(), pixels) << "the reader's next buffer is the one the worker gave back";
  EXPECT_EQ(slot.try_take().value(), std::vector<int>(1000, 8));
  std::vector<int> a(10, 1), b(10, 2);
  slot.exchange(a);
  slot.exchange(b);  // replaces the unread 1s: b gets them back
  EXPECT_EQ(b, std::vector<int>(10, 1));
  EXPECT_EQ(slot.overwritten(), 1u);
  EXPECT_EQ(slot.try_take().value(), std::vector<int>(10, 2));
}

TEST(Latest, CloseWakesAWaiter) {
  mesh::Latest<int> slot;
  std::thread closer([&] {
    std::this_thread::sleep_for(20ms);
    slot.close();
  });
  EXPECT_EQ(slot.wait_take(10s), std::nullopt);  // returns on close, not after 10 s
  closer.join();
}

TEST(BoundedQueue, FullQueueDropsTheOldest) {
  mesh::BoundedQueue<int> q(2);
  q.put(1);
  q.put(2);
  q.put(3);
  EXPECT_EQ(q.dropped(), 1u);
  EXPECT_EQ(q.wait_take(0ms), 2);
  EXPECT_EQ(q.wait_take(0ms), 3);
  EXPECT_EQ(q.wait_take(0ms), std::nullopt);
  EXPECT_THROW(mesh::BoundedQueue<int>(0), std::invalid_argument);
}

TEST(LatestPerSlot, ANewValueReplacesOnlyItsOwnSlotsUnreadOne) {
  mesh::LatestPerSlot<int> slots(3);
  slots.put(0, 10);
  slots.put(2, 30);
  slots.put(0, 11);  // replaces slot 0's unread 10; slot 2 keeps its value
  EXPECT_EQ(slots.overwritten(), 1u);
  EXPECT_EQ(slots.overwritten(0, 1), 1u);
  EXPECT_EQ(slots.overwritten(1, 3), 0u);
  const auto got = slots.wait_take_all(0ms);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], (std::pair<std::size_t, int>{0, 11}));
  EXPECT_EQ(got[1], (std::pair<std::size_t, int>{2, 30}));
  EXPECT_TRUE(slots.wait_take_all(0ms).empty());  // all read
  EXPECT_THROW(slots.put(3, 1), std::out_of_range);
  EXPECT_THROW(mesh::LatestPerSlot<int>(0), std::invalid_argument);
}

TEST(LatestPerSlot, CloseWakesTheWaiterAndUnreadValuesAreStillTaken) {
  mesh::LatestPerSlot<int> slots(2);
  std::thread closer([&] {
    std::this_thread::sleep_for(20ms);
    slots.close();
  });
  EXPECT_TRUE(slots.wait_take_all(10s).empty());  // returns on close, not after 10 s
  closer.join();
  EXPECT_TRUE(slots.closed());
  slots.put(1, 5);  // written before the consumer's last look: not lost
  const auto got = slots.wait_take_all(10s);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].second, 5);
}

// ---- shutdown ------------------------------------------------------------------------------------
TEST(ShutdownSignal, SigtermSetsTheFlagAndWakesTheWaiter) {
  auto& s = mesh::ShutdownSignal::install();
  EXPECT_EQ(&s, &mesh::ShutdownSignal::install());
  ASSERT_FALSE(s.requested());
  std::raise(SIGTERM);
  EXPECT_TRUE(s.wait_for(10s));
  EXPECT_TRUE(s.requested());
  EXPECT_EQ(s.signal_number(), SIGTERM);
}

// ---- participant errors ----------------------------------------------------------------------
namespace {
mesh::MeshConfig unit_config() {
  mesh::MeshConfig c;
  static const int domain = orcamesh::testing::hold_domain_for_the_process();
  c.domain_id = domain;  // held for the process (tests/lib/dds_domain.sh)
  c.drone = "mu" + std::to_string(::getpid());
  c.stats_period_s = 0;
  return c;
}
}  // namespace

TEST(Participant, InvalidConfigOrName_ThrowsInvalidArgument) {
  auto c = unit_config();
  c.drone = "Bad Name";
  EXPECT_THROW(mesh::Participant(c, "x"), std::invalid_argument);
  EXPECT_THROW(mesh::Participant(unit_config(), "Bad Name"), std::invalid_argument);
}

TEST(Participant, MissingQosFile_ThrowsMeshErrorNamingIt) {
  auto c = unit_config();
  c.qos_file = "/nonexistent/orcamesh_qos.xml";
  try {
    mesh::Participant p(c, "x");
    FAIL() << "no exception";
  } catch (const mesh::MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/orcamesh_qos.xml"), std::string::npos) << e.what();
  }
}

TEST(Participant, SameTopicWithAnotherType_ThrowsMeshError) {
  mesh::Participant p(unit_config(), "types");
  auto w = p.make_writer<geometry_msgs::msg::TwistStampedPubSubType>("odometry", mesh::QosKind::sensor);
  EXPECT_THROW(p.make_writer<nav_msgs::msg::OdometryPubSubType>("odometry", mesh::QosKind::sensor), mesh::MeshError);
  // The same type again shares the topic.
  EXPECT_NO_THROW(p.make_writer<geometry_msgs::msg::TwistStampedPubSubType>("odometry", mesh::QosKind::sensor));
}

TEST(Participant, UnknownProfileOrBadOverride_Throw) {
  mesh::Participant p(unit_config(), "profiles");
  mesh::EndpointOptions o;
  o.profile = "no_such_profile";
  EXPECT_THROW(p.make_writer<geometry_msgs::msg::TwistStampedPubSubType>("cmd_velocity", mesh::QosKind::control, {}, o),
               mesh::MeshError);
  mesh::EndpointOptions d;
  d.deadline_s = -1.0;
  EXPECT_THROW(p.make_writer<geometry_msgs::msg::TwistStampedPubSubType>("cmd_velocity", mesh::QosKind::control, {}, d),
               std::invalid_argument);
}

TEST(Participant, StatsListEveryLiveEndpointAndDiscoveryKnowsItself) {
  mesh::Participant p(unit_config(), "stats");
  {
    auto w = p.make_writer<geometry_msgs::msg::TwistStampedPubSubType>("cmd_velocity", mesh::QosKind::control);
    mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> h;
    auto r = p.make_reader<geometry_msgs::msg::TwistStampedPubSubType>("preferred_velocity", mesh::QosKind::control, h);
    ASSERT_TRUE(w.write(t::twist(1)));
    const auto stats = p.stats();
    ASSERT_EQ(stats.size(), 2u);
    EXPECT_EQ(w.stats().sent, 1u);
    EXPECT_EQ(w.stats().type, "geometry_msgs::msg::dds_::TwistStamped_");
    EXPECT_EQ(r.topic(), "rt/" + p.config().drone + "/preferred_velocity");
  }
  EXPECT_TRUE(p.stats().empty()) << "destroyed endpoints must leave the list";
  const auto graph = p.discovery().snapshot();
  ASSERT_FALSE(graph.participants.empty());
  EXPECT_TRUE(graph.participants[0].local);
  EXPECT_EQ(graph.participants[0].name, p.config().drone + "/stats");
}

// The shipped profiles as Fast DDS itself parses them (no participant is made): the reliable
// writers heartbeat every 100 ms and piggyback none (deploy/qos/orcamesh_qos.xml, HEARTBEATS);
// the best-effort sensor writer has no heartbeats to tune; watch_reader asks no deadline or lease.
TEST(ShippedQosProfiles, ReliableWritersHeartbeatEvery100msWithoutPiggybackWatchReaderHasNoTimers) {
  namespace xp = eprosima::fastrtps::xmlparser;
  const std::string file = std::string(ORCAMESH_SOURCE_DIR) + "/deploy/qos/orcamesh_qos.xml";
  ASSERT_EQ(xp::XMLProfileManager::loadXMLFile(file), xp::XMLP_ret::XML_OK) << file;
  for (const char* profile : {"control_writer", "input_writer", "status_writer"}) {
    eprosima::fastrtps::PublisherAttributes a;
    ASSERT_EQ(xp::XMLProfileManager::fillPublisherAttributes(profile, a, false), xp::XMLP_ret::XML_OK) << profile;
    EXPECT_EQ(a.qos.m_reliability.kind, eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS) << profile;
    EXPECT_TRUE(a.qos.disable_heartbeat_piggyback) << profile;
    EXPECT_EQ(a.times.heartbeatPeriod, eprosima::fastrtps::Duration_t(0, 100000000u)) << profile;
  }
  eprosima::fastrtps::PublisherAttributes sensor;
  ASSERT_EQ(xp::XMLProfileManager::fillPublisherAttributes("sensor_writer", sensor, false), xp::XMLP_ret::XML_OK);
  EXPECT_EQ(sensor.qos.m_reliability.kind, eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS);
  // watch_reader: reliable, and neither a deadline nor a lease (no timer restarted per sample).
  eprosima::fastrtps::SubscriberAttributes watch;
  ASSERT_EQ(xp::XMLProfileManager::fillSubscriberAttributes("watch_reader", watch, false), xp::XMLP_ret::XML_OK);
  EXPECT_EQ(watch.qos.m_reliability.kind, eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(watch.qos.m_deadline.period, eprosima::fastrtps::c_TimeInfinite);
  EXPECT_EQ(watch.qos.m_liveliness.lease_duration, eprosima::fastrtps::c_TimeInfinite);
  eprosima::fastrtps::SubscriberAttributes control;
  ASSERT_EQ(xp::XMLProfileManager::fillSubscriberAttributes("control_reader", control, false), xp::XMLP_ret::XML_OK);
  EXPECT_NE(control.qos.m_deadline.period, eprosima::fastrtps::c_TimeInfinite) << "the control path keeps its deadline";
}

TEST(DeployMeshExamples, EveryExampleFileIsAValidMeshSection) {
  const std::filesystem::path dir = std::filesystem::path(ORCAMESH_SOURCE_DIR) / "deploy/mesh";
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++n;
    const auto root = orcamesh::config::Node::load_file(entry.path().string());
    EXPECT_NO_THROW(mesh::mesh_config_from_yaml(root.child("mesh"))) << entry.path();
    EXPECT_NO_THROW(root.reject_unknown_keys()) << entry.path();
  }
  EXPECT_GE(n, 3);
}

namespace orcamesh::mesh {
namespace {

int policy_of_this_thread(int* priority) {
  int policy = 0;
  sched_param sp{};
  pthread_getschedparam(pthread_self(), &policy, &sp);
  *priority = sp.sched_priority;
  return policy;
}

TEST(Realtime, PrioritiesOutsideTheRangeAreRefusedAndLeaveTheThreadAlone) {
  std::thread([] {
    int prio_before = -1, prio = -1;
    const int before = policy_of_this_thread(&prio_before);
    EXPECT_NE(make_thread_realtime(0), "");
    EXPECT_NE(make_thread_realtime(kMaxRtPriority + 1), "");
    EXPECT_EQ(policy_of_this_thread(&prio), before);
    EXPECT_EQ(prio, prio_before);
  }).join();
}

TEST(Realtime, WhenGrantedTheThreadAndThreadsItCreatesRunFifo_OtherwiseItSaysWhyAndStaysTimeShared) {
  // On its own thread, so the test process itself stays time-shared.
  std::thread([] {
    int prio_before = -1, prio = -1;
    const int before = policy_of_this_thread(&prio_before);
    const std::string why = make_thread_realtime(7);
    if (why.empty()) {
      EXPECT_EQ(policy_of_this_thread(&prio), SCHED_FIFO);
      EXPECT_EQ(prio, 7);
      int child_policy = -1, child_prio = -1;  // a thread created later, as Fast DDS's are
      std::thread([&] { child_policy = policy_of_this_thread(&child_prio); }).join();
      EXPECT_EQ(child_policy, SCHED_FIFO);
      EXPECT_EQ(child_prio, 7);
    } else {
      EXPECT_EQ(policy_of_this_thread(&prio), before) << why;  // refused: unchanged
      EXPECT_EQ(prio, prio_before);
      EXPECT_FALSE(apply_rt_priority(7, "mesh_unit_test"));
    }
    EXPECT_FALSE(apply_rt_priority(0, "mesh_unit_test"));  // 0: nothing asked, nothing done
  }).join();
}

TEST(Realtime, TheOptionRefusesAPriorityOutOfRange) {
  CLI::App app;
  int p = 0;
  add_rt_priority_option(app, p);
  EXPECT_THROW(app.parse(std::vector<std::string>{"99", "--rt-priority"}), CLI::ValidationError);
  app.parse(std::vector<std::string>{"10", "--rt-priority"});
  EXPECT_EQ(p, 10);
}

}  // namespace
}  // namespace orcamesh::mesh
