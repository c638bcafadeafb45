// orcamesh_liveview over real DDS (localhost mode, a domain of this test): a peer plays the
// simulator's motion capture (100 Hz) and drone1's estimator and avoidance (relative states and
// commands at 33 Hz). Hostile samples (stamps far ahead, NaN, a drone1 sample that names drone2)
// are refused and counted; the page's scene (/state.json) shows the genuine samples after them.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/test_peer/hostile.hpp"
#include "orcamesh/test_peer/received.hpp"
#include "orcamesh/test_peer/service_process.hpp"
#include "orcamesh/test_peer/test_bed.hpp"

namespace mesh = orcamesh::mesh;
namespace peer = orcamesh::test_peer;

namespace {

using MocapT = orcamesh_msgs::msg::MocapFramePubSubType;
using StatesT = orcamesh_msgs::msg::RelativeStatesPubSubType;
using TwistT = geometry_msgs::msg::TwistStampedPubSubType;

constexpr int kBurst = 20;
const int kPort = 43000 + ::getpid() % 10000;

/// The body of GET `path` on 127.0.0.1:kPort (empty when it cannot be had).
std::string http_get(const std::string& path) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(kPort));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string out;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) {
    const std::string req = "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
    if (::send(fd, req.data(), req.size(), 0) == static_cast<ssize_t>(req.size())) {
      char buf[4096];
      for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) out.append(buf, static_cast<std::size_t>(n));
    }
  }
  ::close(fd);
  const auto body = out.find("\r\n\r\n");
  return body == std::string::npos ? std::string() : out.substr(body + 4);
}

/// drone1's estimate of drone2 at (3, 0, 0) m, stamped stamp_s, observer `observer`.
orcamesh_msgs::msg::RelativeStates states(double stamp_s, const std::string& observer) {
  orcamesh_msgs::msg::RelativeStates m;
  m.header(peer::velocity(stamp_s, 0.0, 0.0, 0.0).header());
  m.drone(observer);
  orcamesh_msgs::msg::RelativeState s;
  s.other_drone("drone2");
  s.other_tag_id(4);
  s.p_rel_world().x(3.0);
  std::array<double, 36> cov{};
  for (int i = 0; i < 6; ++i) cov[static_cast<std::size_t>(7 * i)] = 0.01;
  s.covariance(cov);
  s.tracked(true);
  m.states({s});
  return m;
}

class LiveviewOverDds : public ::testing::Test {
 protected:
  void SetUp() override {
    bed_.emplace(std::vector<std::string>{ORCAMESH_SERVICE_EXE, "--listen", "127.0.0.1:" + std::to_string(kPort),
                                          "--scenario", ORCAMESH_SCENARIO},
                 ORCAMESH_QOS_FILE, "liveview_test_peer");
    mocap_ = bed_->peer().make_writer<MocapT>(mesh::topics::mocap, mesh::QosKind::control, {}, {}, mesh::topics::world);
    states_ = bed_->peer().make_writer<StatesT>(mesh::topics::relative_states, mesh::QosKind::control);
    cmd_ = bed_->peer().make_writer<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control);
    world_.emplace(0.01, [this] {
      if (hostile_.take()) send_hostile();
      const double now = mesh::wall_now_s();
      mocap_.write(peer::mocap_frame(now));
      if (tick_++ % 3 == 0) {
        states_.write(states(now, "drone1"));
        cmd_.write(peer::velocity(now, 0.3, 0.0, 0.0));
      }
    });
  }

  void TearDown() override {
    world_.reset();
    bed_.reset();
  }

  /// On the peer's thread: motion capture at every hostile stamp, then one NaN frame, one
  /// drone1 estimate that names drone2 as its observer and one NaN command, each followed by a
  /// pause, so that the live view's keep-last-1 readers take each of those single samples.
  void send_hostile() {
    const double now = mesh::wall_now_s();
    for (const auto& stamp : peer::hostile_stamps(now, kBurst)) {
      auto f = peer::mocap_frame(now);
      f.header().stamp(stamp);
      mocap_.write(f);
    }
    const auto pause = [] { std::this_thread::sleep_for(std::chrono::milliseconds(300)); };
    pause();
    auto nan_frame = peer::mocap_frame(mesh::wall_now_s());
    nan_frame.bodies()[0].pose_world_body().position().x(std::nan(""));
    mocap_.write(nan_frame);
    pause();
    states_.write(states(mesh::wall_now_s(), "drone2"));
    pause();
    cmd_.write(peer::velocity(mesh::wall_now_s(), std::nan(""), 0.0, 0.0));
    pause();
    hostile_.done(mesh::wall_now_s());
  }

  bool all_matched() const {
    return mocap_.stats().matched >= 1 && states_.stats().matched >= 1 && cmd_.stats().matched >= 1;
  }

  std::optional<peer::TestBed> bed_;
  mesh::Writer<MocapT> mocap_;
  mesh::Writer<StatesT> states_;
  mesh::Writer<TwistT> cmd_;
  peer::OneShot hostile_;
  long tick_ = 0;
  std::optional<peer::Ticker> world_;
};

TEST_F(LiveviewOverDds, GivenHostileSamplesThenEachSingleOneIsCountedNoneIsShownAndTheGenuineSceneGoesOn) {
  // The live view subscribes to drone1's topics once discovery shows their writers.
  for (int i = 0; i < 300 && !all_matched(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(all_matched()) << "the live view's readers did not match";
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  hostile_.request();
  const double resumed = hostile_.wait_done();
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  ASSERT_TRUE(bed_->service().alive()) << "a hostile sample stopped the live view";

  const auto state = nlohmann::json::parse(http_get("/state.json"), nullptr, false);
  ASSERT_TRUE(state.is_object() && state.contains("scene")) << "no scene at /state.json";
  const auto& scene = state["scene"];
  // The scene's clock follows the genuine frames after the hostile ones (a frame stamped
  // 2^31 s or 60 s ahead would have frozen it there), by their own stamps.
  EXPECT_GE(scene["stamp_s"].get<double>(), resumed);
  EXPECT_LE(scene["stamp_s"].get<double>(), mesh::wall_now_s() + 0.5);
  const nlohmann::json* d1 = nullptr;
  for (const auto& d : scene["drones"])
    if (d["name"] == "drone1") d1 = &d;
  ASSERT_NE(d1, nullptr) << scene.dump();
  ASSERT_TRUE((*d1)["p"].is_array()) << d1->dump();
  EXPECT_TRUE(std::isfinite((*d1)["p"][0].get<double>())) << d1->dump();
  ASSERT_EQ((*d1)["estimates"].size(), 1u) << d1->dump();
  EXPECT_EQ((*d1)["estimates"][0]["other"], "drone2");
  EXPECT_DOUBLE_EQ((*d1)["estimates"][0]["p_rel"][0].get<double>(), 3.0);
  ASSERT_TRUE((*d1)["command"].is_object()) << d1->dump();
  EXPECT_DOUBLE_EQ((*d1)["command"]["v"][0].get<double>(), 0.3);

  const auto stopped = bed_->service().stop();
  EXPECT_TRUE(stopped.clean) << "the live view must exit cleanly on SIGTERM";
  const auto c = peer::counters_of(stopped.out, "liveview");
  ASSERT_TRUE(c.has_value()) << stopped.out;
  // The three single samples (NaN frame, estimate naming drone2, NaN command) each, and of the
  // burst of 1 + kBurst frames stamped ahead at least the newest (a keep-last-1 best-effort
  // reader may be handed only that one); nothing genuine.
  const double rejected = c->get("rejected_samples").value_or(-1);
  EXPECT_GE(rejected, 4) << stopped.out;
  EXPECT_LE(rejected, 3 + 1 + kBurst) << stopped.out;
}

}  // namespace
