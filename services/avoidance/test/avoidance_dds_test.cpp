// orcamesh_avoidance over real DDS (localhost mode, a private domain): a peer plays the pilot,
// the flight controller's odometry and the estimator, and reads what the service commands.
// Each failsafe of avoidance_main.cpp is checked from the commands' own stamps.
#include <atomic>
#include <array>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/test_peer/hostile.hpp"
#include "orcamesh/test_peer/received.hpp"
#include "orcamesh/test_peer/service_process.hpp"
#include "orcamesh/test_peer/test_bed.hpp"

namespace mesh = orcamesh::mesh;
namespace peer = orcamesh::test_peer;

namespace {

using OdomT = nav_msgs::msg::OdometryPubSubType;
using TwistT = geometry_msgs::msg::TwistStampedPubSubType;
using RelT = orcamesh_msgs::msg::RelativeStatesPubSubType;
using StatusT = orcamesh_msgs::msg::AvoidanceStatusPubSubType;

struct Cmd {
  double stamp_s = 0.0;
  double x = 0.0, y = 0.0, z = 0.0;
};

/// What the peer publishes each 1/30 s.
struct Script {
  std::atomic<bool> pilot{true};
  std::atomic<bool> estimator{true};
  std::atomic<bool> neighbour{false};    // one drone 3 m ahead, closing head-on at 1.4 m/s
  std::atomic<bool> coasting{false};     // ... reported as coasting (out of view)
  std::atomic<bool> nan_preferred{false};
  std::atomic<bool> nan_relative{false};
  int ahead_burst = 20;
};

class AvoidanceOverDds : public ::testing::Test {
 protected:
  void SetUp() override {
    bed_.emplace(std::vector<std::string>{ORCAMESH_SERVICE_EXE, "--scenario", ORCAMESH_SCENARIO, "--drone",
                                              "drone1"}, ORCAMESH_QOS_FILE,
                 "avoidance_test_peer");

    odom_ = bed_->peer().make_writer<OdomT>(mesh::topics::odometry, mesh::QosKind::sensor);
    pref_ = bed_->peer().make_writer<TwistT>(mesh::topics::preferred_velocity, mesh::QosKind::control);
    rel_ = bed_->peer().make_writer<RelT>(mesh::topics::relative_states, mesh::QosKind::control);
    mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> h;
    h.on_sample = [this](const geometry_msgs::msg::TwistStamped& t, const mesh::SampleMeta&) {
      const double stamp = mesh::to_seconds(t.header().stamp());
      cmds_.add(stamp, {stamp, t.twist().linear().x(), t.twist().linear().y(), t.twist().linear().z()});
    };
    cmd_ = bed_->peer().make_reader<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control, std::move(h));
    mesh::ReaderHandlers<orcamesh_msgs::msg::AvoidanceStatus> sh;
    sh.on_sample = [this](const orcamesh_msgs::msg::AvoidanceStatus& s, const mesh::SampleMeta&) {
      std::lock_guard<std::mutex> lock(mutex_);
      last_status_ = s;
    };
    status_ = bed_->peer().make_reader<StatusT>(mesh::topics::avoidance_status, mesh::QosKind::status, std::move(sh));
    publisher_.emplace(1.0 / 30.0, [this] { publish(); });
  }

  void TearDown() override {
    publisher_.reset();
    stop_service();
  }

  /// Stops the service (SIGTERM), expects a clean exit, returns its stdout.
  std::string stop_service() {
    const auto stopped = bed_->service().stop();
    EXPECT_TRUE(stopped.clean) << "the service must exit cleanly on SIGTERM";
    return stopped.out;
  }

  /// One hostile round: every input at each hostile stamp ({INT32_MAX, 999999999}, then a
  /// burst 60 s ahead: what a peer that owns no clock, or a malicious one, can send), with
  /// values no genuine sample has (an empty RelativeStates would erase the real neighbours).
  void send_hostile(double now) {
    for (const auto& stamp : peer::hostile_stamps(now, script_.ahead_burst)) {
      auto o = peer::hover_odometry("drone1", now, -2.0);
      o.header().stamp(stamp);
      odom_.write(o);
      auto p = peer::velocity(now, 0.0, 1.5, 0.0);
      p.header().stamp(stamp);
      pref_.write(p);
      orcamesh_msgs::msg::RelativeStates r;
      r.header().stamp(stamp);
      r.header().frame_id("world");
      r.drone("drone1");
      rel_.write(r);
    }
  }

  /// Each 1/30 s on the publisher's thread: what the script says.
  void publish() {
    const double now = mesh::wall_now_s();
    if (hostile_.take()) {
      send_hostile(now);
      hostile_.done(mesh::wall_now_s());
    }
    odom_.write(peer::hover_odometry("drone1", now, 0.7));
    if (script_.pilot) {
      pref_.write(peer::velocity(now, script_.nan_preferred ? std::nan("") : 0.7, 0.0, 0.0));
      last_pref_stamp_ = now;
    }
    if (script_.estimator) {
      orcamesh_msgs::msg::RelativeStates r;
      r.header().stamp(mesh::from_seconds(now));
      r.header().frame_id("world");
      r.drone("drone1");
      if (script_.neighbour) {
        orcamesh_msgs::msg::RelativeState s;
        s.other_drone("drone2");
        s.other_tag_id(4);
        s.p_rel_world().x(script_.nan_relative ? std::nan("") : 3.0);
        s.p_rel_world().y(0.02);
        s.v_rel_world().x(-1.4);
        std::array<double, 36> cov{};
        for (int k = 0; k < 6; ++k) cov[static_cast<std::size_t>(7 * k)] = 0.01;
        s.covariance(cov);
        s.tracked(!script_.coasting);
        s.age_s(script_.coasting ? 0.5 : 0.0);
        r.states().push_back(s);
      }
      rel_.write(r);
      last_rel_stamp_ = now;
    }
  }

  /// Commands stamped after `t0`.
  std::vector<Cmd> commands_since(double t0) const { return values(cmds_.since(t0)); }
  /// Waits (bounded) until at least n commands stamped after t0 arrived.
  std::vector<Cmd> wait_commands(double t0, std::size_t n, double max_wait_s = 10.0) const {
    return values(cmds_.wait_since(t0, n, max_wait_s));
  }
  /// The stamp of the service's first command that is not a hover: from then on it has its
  /// inputs (its start-up, which a loaded or sanitized build makes longer, is over). Fails the
  /// test if none comes within 10 s.
  double flying_since() const {
    const std::optional<double> t = cmds_.wait_first([](const Cmd& c) { return c.x != 0.0 || c.y != 0.0 || c.z != 0.0; });
    EXPECT_TRUE(t.has_value()) << "the service never commanded anything but hover";
    return t.value_or(mesh::wall_now_s());
  }
  static std::vector<Cmd> values(const std::vector<std::pair<double, Cmd>>& stamped) {
    std::vector<Cmd> out;
    for (const auto& [stamp, c] : stamped) out.push_back(c);
    return out;
  }

  std::optional<peer::TestBed> bed_;
  mesh::Writer<OdomT> odom_;
  mesh::Writer<TwistT> pref_;
  mesh::Writer<RelT> rel_;
  mesh::Reader<TwistT> cmd_;
  mesh::Reader<StatusT> status_;
  Script script_;
  std::atomic<double> last_pref_stamp_{0.0};
  std::atomic<double> last_rel_stamp_{0.0};
  peer::OneShot hostile_;
  peer::Received<Cmd> cmds_;
  std::mutex mutex_;  // last_status_
  std::optional<orcamesh_msgs::msg::AvoidanceStatus> last_status_;
  std::optional<peer::Ticker> publisher_;
};

bool is_hover(const Cmd& c) { return c.x == 0.0 && c.y == 0.0 && c.z == 0.0; }

TEST_F(AvoidanceOverDds, GivenNobodyNearWhenPilotPushesThenCommandIsThePilotsVelocity) {
  const auto cmds = wait_commands(flying_since(), 10);
  ASSERT_GE(cmds.size(), 10u) << "no commands from the service";
  for (const Cmd& c : cmds) {
    EXPECT_NEAR(c.x, 0.7, 1e-9);
    EXPECT_NEAR(c.y, 0.0, 1e-9);
    EXPECT_NEAR(c.z, 0.0, 1e-9);
  }
}

TEST_F(AvoidanceOverDds, GivenHeadOnNeighbourThenCommandTurnsAsideAndStatusReportsU) {
  script_.neighbour = true;
  const auto cmds = wait_commands(flying_since(), 10);
  ASSERT_GE(cmds.size(), 10u);
  for (const Cmd& c : cmds) {
    EXPECT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z));
    EXPECT_GT(std::hypot(c.x - 0.7, c.y, c.z), 0.05) << "ORCA must change a colliding velocity";
    EXPECT_FALSE(is_hover(c)) << "a neighbour ahead is avoided, not hovered for";
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ASSERT_TRUE(last_status_.has_value());
  ASSERT_EQ(last_status_->neighbours().size(), 1u);
  const auto& u = last_status_->neighbours()[0].u();
  EXPECT_GT(std::hypot(u.x(), u.y(), u.z()), 0.01);
  EXPECT_EQ(last_status_->mode(), orcamesh_msgs::msg::AvoidanceStatus_Constants::MODE_NORMAL);
}

TEST_F(AvoidanceOverDds, GivenCoastingNeighbourThenItStillConstrains) {
  script_.neighbour = true;
  script_.coasting = true;
  const auto cmds = wait_commands(flying_since(), 10);
  ASSERT_GE(cmds.size(), 10u);
  for (const Cmd& c : cmds) {
    EXPECT_GT(std::hypot(c.x - 0.7, c.y, c.z), 0.05);
    EXPECT_FALSE(is_hover(c)) << "a coasting track still constrains: avoided, not hovered for";
  }
}

TEST_F(AvoidanceOverDds, GivenPilotStopsThenHoverWithinTwoDeadlinePeriodsOfTheLastSample) {
  (void)wait_commands(flying_since(), 5);
  script_.pilot = false;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double last_pref = last_pref_stamp_;
  const auto cmds = wait_commands(last_pref + 1.5, 3);
  ASSERT_FALSE(cmds.empty());
  EXPECT_TRUE(is_hover(cmds.back())) << "still flying 1.5 s after the pilot went silent";
  // The first hover command is stamped within the core's deadline (0.3 s) plus two DDS
  // deadline periods (2 x 0.2 s) of the last preferred sample.
  std::optional<double> first_hover;
  for (const Cmd& c : commands_since(last_pref))
    if (is_hover(c)) {
      first_hover = c.stamp_s;
      break;
    }
  ASSERT_TRUE(first_hover.has_value());
  EXPECT_LE(*first_hover - last_pref, 0.3 + 2 * 0.2);
}

TEST_F(AvoidanceOverDds, GivenEstimatorStopsThenHoverNotBlindFlight) {
  script_.neighbour = true;
  (void)wait_commands(flying_since(), 5);
  script_.estimator = false;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double last_rel = last_rel_stamp_;
  const auto cmds = wait_commands(last_rel + 1.5, 3);
  ASSERT_FALSE(cmds.empty()) << "the service must keep commanding (hover) without relative states";
  EXPECT_TRUE(is_hover(cmds.back()));
  std::optional<double> first_hover;
  for (const Cmd& c : commands_since(last_rel))
    if (is_hover(c)) {
      first_hover = c.stamp_s;
      break;
    }
  ASSERT_TRUE(first_hover.has_value());
  EXPECT_LE(*first_hover - last_rel, 0.3 + 2 * 0.2);
}

TEST_F(AvoidanceOverDds, GivenNanInputsThenTheyAreDroppedAndNoCommandIsNan) {
  script_.neighbour = true;
  script_.nan_relative = true;
  script_.nan_preferred = true;
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  const auto cmds = commands_since(0.0);
  for (const Cmd& c : cmds) EXPECT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z));
  // Every preferred sample was NaN: the core never had a pilot, so every command is a hover.
  for (const Cmd& c : cmds) EXPECT_TRUE(is_hover(c));
  EXPECT_GT(rel_.stats().sent, 30u);
}

TEST_F(AvoidanceOverDds, GivenFarFutureStampsThenServiceStaysUpCountsThemAndCommandsFromGenuineInput) {
  (void)wait_commands(mesh::wall_now_s() + 0.5, 5);
  hostile_.request();
  const double resumed = hostile_.wait_done();  // genuine samples follow at once, every 1/30 s
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_TRUE(bed_->service().alive()) << "a far-future stamp stopped the service";
  const auto after = commands_since(resumed);
  ASSERT_FALSE(after.empty()) << "no command from genuine input after the hostile samples";
  // Commands carry their data's stamp: the first is from a genuine sample of the first 0.2 s
  // after the burst (stalls of this machine do not move stamps), and none is the hostile
  // velocity or a hover for want of input.
  EXPECT_LE(after.front().stamp_s - resumed, 0.2);
  for (const Cmd& c : after) {
    EXPECT_LT(c.stamp_s, resumed + 30.0) << "a command stamped with a hostile stamp";
    EXPECT_NEAR(c.x, 0.7, 1e-9);
    EXPECT_NEAR(c.y, 0.0, 1e-9);
  }
  // Each hostile sample counted: 3 inputs x (1 + burst) dropped as ahead of the clock.
  const std::string out = stop_service();
  const auto c = peer::counters_of(out, "avoidance");
  ASSERT_TRUE(c.has_value()) << out;
  EXPECT_GE(c->get("dropped_stamp_ahead").value_or(-1), 3 * (1 + script_.ahead_burst)) << out;
}

}  // namespace
