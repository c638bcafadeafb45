// DDS Security of the mesh over real DDS (label `mesh`): who may read and write what is
// decided by certificates and signed permissions (deploy/security/make-pki.sh), not by the
// names participants give themselves. Participants of one process on loopback only (localhost
// discovery), a domain of this test's own.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/testing/dds_domain.hpp"
#include "orcamesh/wire/twist.hpp"

namespace mesh = orcamesh::mesh;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using TwistT = geometry_msgs::msg::TwistStampedPubSubType;

namespace {

int test_domain() {
  return orcamesh::testing::hold_domain_for_the_process();  // no test beside it takes it
}

// The material make_security_test_pki.sh made (a CTest fixture): genuine/, foreign/, forged/.
struct Pki {
  fs::path root = [] {
    const char* dir = std::getenv("ORCAMESH_TEST_PKI");
    return fs::path(dir ? dir : "");
  }();
  fs::path genuine() const { return root / "genuine"; }
  fs::path foreign() const { return root / "foreign"; }
  fs::path forged() const { return root / "forged"; }
};

const Pki& pki() {
  static Pki p;
  if (p.root.empty() || !fs::is_directory(p.genuine())) {
    ADD_FAILURE() << "ORCAMESH_TEST_PKI does not name the fixture's material (make_security_test_pki.sh)";
  }
  return p;
}

mesh::MeshConfig config(int domain, const std::string& ns, const fs::path& security_dir) {
  mesh::MeshConfig c;
  c.domain_id = domain;
  c.drone = ns;
  c.stats_period_s = 0;
  c.security.dir = security_dir.string();
  return c;
}

// Counts the valid samples a reader gets.
struct Counter {
  std::atomic<int> samples{0};
  mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> handlers() {
    mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> h;
    h.on_sample = [this](const geometry_msgs::msg::TwistStamped&, const mesh::SampleMeta&) { ++samples; };
    return h;
  }
};

// Writes a fresh velocity every 20 ms for `duration`.
void write_for(mesh::Writer<TwistT>& w, std::chrono::milliseconds duration) {
  const auto end = std::chrono::steady_clock::now() + duration;
  while (std::chrono::steady_clock::now() < end) {
    w.write(orcamesh::wire::encode_velocity({mesh::wall_now_s(), {0.1, 0.0, 0.0}}));
    std::this_thread::sleep_for(20ms);
  }
}

}  // namespace

TEST(MeshSecurity, OnlyAnAuthenticatedPermittedReaderGetsSamples_NoCertificateAndForeignCaGetNothing) {
  const int domain = test_domain();
  mesh::Participant pilot(config(domain, "drone1", pki().genuine()), "pilot");
  auto writer = pilot.make_writer<TwistT>(mesh::topics::preferred_velocity, mesh::QosKind::control);

  Counter genuine, no_cert, foreign;
  mesh::Participant avoidance(config(domain, "drone1", pki().genuine()), "avoidance");
  auto r1 = avoidance.make_reader<TwistT>(mesh::topics::preferred_velocity, mesh::QosKind::control, genuine.handlers());
  mesh::Participant open(config(domain, "drone1", ""), "avoidance");  // no security at all
  auto r2 = open.make_reader<TwistT>(mesh::topics::preferred_velocity, mesh::QosKind::control, no_cert.handlers());
  mesh::Participant stranger(config(domain, "drone1", pki().foreign()), "avoidance");
  auto r3 = stranger.make_reader<TwistT>(mesh::topics::preferred_velocity, mesh::QosKind::control, foreign.handlers());

  write_for(writer, 3000ms);
  EXPECT_GE(genuine.samples.load(), 50) << "the permitted reader must get the samples";
  EXPECT_EQ(no_cert.samples.load(), 0) << "a participant without a certificate must get nothing";
  EXPECT_EQ(foreign.samples.load(), 0) << "a certificate of an unknown CA must get nothing";
}

TEST(MeshSecurity, WritesWithoutACertificateOrWithForgedPermissionsReachNoReader) {
  const int domain = test_domain();
  Counter at_vehicle;
  mesh::Participant sim(config(domain, "world", pki().genuine()), "sim");
  auto reader = sim.make_reader<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control, at_vehicle.handlers(), {},
                                        "drone1");

  mesh::Participant open(config(domain, "drone1", ""), "avoidance");
  auto w_open = open.make_writer<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control);
  // Genuine drone2 certificate, permissions for drone1's commands signed by another CA: its
  // own check passes (it trusts that CA), the vehicle's does not.
  auto forged_cfg = config(domain, "drone2", pki().forged());
  mesh::Participant forger(forged_cfg, "avoidance");
  auto w_forged = forger.make_writer<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control, {}, {}, "drone1");
  write_for(w_open, 1500ms);
  write_for(w_forged, 1500ms);
  EXPECT_EQ(at_vehicle.samples.load(), 0) << "commands from an unauthenticated or forged writer reached the vehicle";

  // The genuine avoidance of drone1 reaches it (the reader was listening all along).
  mesh::Participant avoidance(config(domain, "drone1", pki().genuine()), "avoidance");
  auto w = avoidance.make_writer<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control);
  write_for(w, 3000ms);
  EXPECT_GE(at_vehicle.samples.load(), 50);
}

TEST(MeshSecurity, PermissionsRefuseWritersOutsideAnIdentitysOwnTopics) {
  const int domain = test_domain();
  // drone2's avoidance and pilot may not write drone1's command topics.
  mesh::Participant avoidance2(config(domain, "drone2", pki().genuine()), "avoidance");
  EXPECT_THROW(avoidance2.make_writer<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control, {}, {}, "drone1"),
               mesh::MeshError);
  EXPECT_THROW(
      avoidance2.make_writer<TwistT>(mesh::topics::preferred_velocity, mesh::QosKind::control, {}, {}, "drone1"),
      mesh::MeshError);
  EXPECT_NO_THROW(avoidance2.make_writer<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control));
  mesh::Participant pilot2(config(domain, "drone2", pki().genuine()), "pilot");
  EXPECT_THROW(pilot2.make_writer<TwistT>(mesh::topics::preferred_velocity, mesh::QosKind::control, {}, {}, "drone1"),
               mesh::MeshError);
  EXPECT_THROW(pilot2.make_writer<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control), mesh::MeshError);
  EXPECT_NO_THROW(pilot2.make_writer<TwistT>(mesh::topics::preferred_velocity, mesh::QosKind::control));
  // The monitor reads everything and writes nothing.
  mesh::Participant monitor(config(domain, "world", pki().genuine()), "monitor");
  for (const char* ns : {"drone1", "drone2", "world"}) {
    EXPECT_THROW(monitor.make_writer<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control, {}, {}, ns),
                 mesh::MeshError)
        << ns;
  }
  Counter c;
  EXPECT_NO_THROW(monitor.make_reader<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control, c.handlers(), {},
                                              "drone1"));
}

TEST(MeshSecurity, EveryDeployedIdentityMayAnnounceItselfInTheRos2Graph) {
  // make-pki.sh grants every identity ros_discovery_info (and the governance signs it): with
  // security on, DDS accepts each participant's graph writer, drone services and observers alike.
  const int domain = test_domain();
  for (const auto& [ns, name] : std::vector<std::pair<std::string, std::string>>{
           {"drone1", "detector"}, {"drone2", "avoidance"}, {"drone1", "pilot"}, {"world", "sim"},
           {"world", "groundtruth_logger"}, {"world", "monitor"}}) {
    mesh::Participant p(config(domain, ns, pki().genuine()), name);
    EXPECT_TRUE(p.in_ros_graph()) << ns << "/" << name;
  }
}

TEST(MeshSecurity, AnExpiredCertificateIsRefused) {
  const int domain = test_domain();
  EXPECT_THROW(mesh::Participant(config(domain, "drone9", pki().genuine()), "expired"), mesh::MeshError);
}

TEST(MeshSecurity, DiscoveryReportsTheCertifiedIdentityOfEachParticipant) {
  const int domain = test_domain();
  mesh::Participant observer(config(domain, "world", pki().genuine()), "monitor");
  mesh::Participant detector(config(domain, "drone1", pki().genuine()), "detector");
  std::string identity;
  for (int i = 0; i < 100 && identity.empty(); ++i) {
    for (const auto& p : observer.discovery().snapshot().participants) {
      if (p.name == "drone1/detector") identity = p.identity;
    }
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_EQ(identity, "drone1.detector");
}

TEST(MeshSecurityConfig, MissingMaterialFailsAtStartUpNamingTheKeyAndTheFile) {
  auto c = config(test_domain(), "drone7", pki().genuine());  // drone7 has no identity
  try {
    mesh::Participant p(c, "detector");
    FAIL() << "a participant without its identity files started";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mesh.security.dir"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("drone7.detector"), std::string::npos) << e.what();
  }
  c.security.dir = "/nonexistent/orcamesh-pki";
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c.security.dir = pki().genuine().string();
  c.discovery = mesh::DiscoveryMode::server;
  try {
    c.validate();
    FAIL() << "security with a discovery server was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mesh.discovery"), std::string::npos) << e.what();
  }
}

namespace {
// Parses argv with the standard mesh options and resolves them.
mesh::MeshConfig resolve(std::vector<std::string> args, mesh::MeshOptions& options) {
  CLI::App app;
  options.add_to(app);
  args.insert(args.begin(), "test");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  app.parse(static_cast<int>(argv.size()), argv.data());
  return options.resolve();
}
}  // namespace

TEST(MeshSecurityConfig, ExecutablesRequireSecurityOrAnExplicitInsecureFlag) {
  ::unsetenv("ORCAMESH_SECURITY_DIR");
  ::unsetenv("ORCAMESH_INSECURE");
  {
    mesh::MeshOptions o;
    try {
      resolve({}, o);
      FAIL() << "started without security and without --insecure";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("mesh.security"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("--insecure"), std::string::npos) << e.what();
    }
  }
  {
    mesh::MeshOptions o;
    const auto c = resolve({"--insecure"}, o);
    EXPECT_TRUE(o.insecure());
    EXPECT_FALSE(c.security.enabled());
  }
  {
    mesh::MeshOptions o;
    const auto c = resolve({"--security", pki().genuine().string()}, o);
    EXPECT_FALSE(o.insecure());
    EXPECT_EQ(c.security.dir, pki().genuine().string());
  }
  ::setenv("ORCAMESH_SECURITY_DIR", pki().genuine().c_str(), 1);
  {
    mesh::MeshOptions o;
    const auto c = resolve({}, o);
    EXPECT_EQ(c.security.dir, pki().genuine().string()) << "the environment names the material";
  }
  ::setenv("ORCAMESH_INSECURE", "1", 1);
  {
    mesh::MeshOptions o;
    const auto c = resolve({}, o);
    EXPECT_TRUE(o.insecure()) << "ORCAMESH_INSECURE=1 is the explicit development switch";
    EXPECT_FALSE(c.security.enabled());
  }
  ::setenv("ORCAMESH_INSECURE", "0", 1);
  {
    mesh::MeshOptions o;
    const auto c = resolve({}, o);
    EXPECT_FALSE(o.insecure());
    EXPECT_TRUE(c.security.enabled());
  }
  ::unsetenv("ORCAMESH_SECURITY_DIR");
  ::unsetenv("ORCAMESH_INSECURE");
}
