// orcamesh_estimator over real DDS (localhost mode, a domain of this test): a peer plays drone1's
// flight controller (hovering odometry at 60 Hz), its detector (drone2's tag 4 straight ahead
// at 3 m, 30 Hz) and its avoidance (commands at rest), and reads the relative states. Hostile
// stamps on every input are counted and dropped; states resume from genuine input, judged from
// the states' own stamps (their data time), never from the wall clock. A camera whose frames turn
// blind (no tag, no contrast: back-lit) is reported on the states after camera_blind_after_s of
// its frames' stamps, never earlier, and cleared when it sees again.
#include <atomic>
#include <chrono>
#include <cstdint>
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
using DetT = orcamesh_msgs::msg::DetectionsPubSubType;
using TwistT = geometry_msgs::msg::TwistStampedPubSubType;
using RelT = orcamesh_msgs::msg::RelativeStatesPubSubType;

constexpr int kBurst = 20;

struct State {
  bool drone2_tracked = false;
  double p_x_m = 0.0;
  std::uint32_t blind_cameras = 0;
};

class EstimatorOverDds : public ::testing::Test {
 protected:
  void SetUp() override {
    bed_.emplace(std::vector<std::string>{ORCAMESH_SERVICE_EXE, "--scenario", ORCAMESH_SCENARIO, "--drone",
                                              "drone1"}, ORCAMESH_QOS_FILE,
                 "estimator_test_peer");
    odom_ = bed_->peer().make_writer<OdomT>(mesh::topics::odometry, mesh::QosKind::sensor);
    det_ = bed_->peer().make_writer<DetT>(mesh::topics::detections, mesh::QosKind::control);
    cmd_ = bed_->peer().make_writer<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control);
    mesh::ReaderHandlers<orcamesh_msgs::msg::RelativeStates> h;
    h.on_sample = [this](const orcamesh_msgs::msg::RelativeStates& r, const mesh::SampleMeta&) {
      State s;
      for (const auto& x : r.states()) {
        if (x.other_drone() == "drone2") s = {x.tracked(), x.p_rel_world().x()};
      }
      s.blind_cameras = r.blind_cameras();
      states_.add(mesh::to_seconds(r.header().stamp()), s);
    };
    rel_ = bed_->peer().make_reader<RelT>(mesh::topics::relative_states, mesh::QosKind::control, std::move(h));
    // 60 Hz: odometry each tick, a detection and a command every second tick.
    inputs_.emplace(1.0 / 60.0, [this] {
      if (hostile_.take()) send_hostile();
      const double now = mesh::wall_now_s();
      odom_.write(peer::hover_odometry("drone1", now));
      if (tick_++ % 2 == 0) {
        auto d = peer::tag_detections("drone1", now);
        d.image_contrast(180.0F);
        if (blind_.load()) {  // a back-lit frame: nothing seen, too little contrast for a tag
          d.detections().clear();
          d.image_contrast(4.0F);
          d.camera_blind(true);
          double unset = -1.0;
          first_blind_s_.compare_exchange_strong(unset, now);
        }
        det_.write(d);
        cmd_.write(peer::velocity(now, 0.0, 0.0, 0.0));
      }
    });
  }

  void TearDown() override { inputs_.reset(); }

  /// On the peer's thread, before its next genuine samples: each input at every hostile stamp.
  void send_hostile() {
    const double now = mesh::wall_now_s();
    for (const auto& stamp : peer::hostile_stamps(now, kBurst)) {
      auto o = peer::hover_odometry("drone1", now, -2.0);  // a velocity no genuine sample has
      o.header().stamp(stamp);
      odom_.write(o);
      auto d = peer::tag_detections("drone1", now);
      d.header().stamp(stamp);
      det_.write(d);
      auto c = peer::velocity(now, 1.5, 0.0, 0.0);
      c.header().stamp(stamp);
      cmd_.write(c);
    }
    hostile_.done(mesh::wall_now_s());
  }

  std::optional<peer::TestBed> bed_;
  mesh::Writer<OdomT> odom_;
  mesh::Writer<DetT> det_;
  mesh::Writer<TwistT> cmd_;
  mesh::Reader<RelT> rel_;
  peer::Received<State> states_;
  peer::OneShot hostile_;
  std::atomic<bool> blind_{false};
  std::atomic<double> first_blind_s_{-1.0};  // stamp of the first blind frame written
  long tick_ = 0;
  std::optional<peer::Ticker> inputs_;
};

TEST_F(EstimatorOverDds, GivenDetectionsAndOdometryThenDrone2IsTrackedAboutThreeMetresAhead) {
  const auto states = states_.wait_since(mesh::wall_now_s() + 1.0, 10);
  ASSERT_GE(states.size(), 10u) << "no relative states from the service";
  EXPECT_TRUE(states.back().second.drone2_tracked);
  EXPECT_NEAR(states.back().second.p_x_m, 3.0, 0.5);
}

TEST_F(EstimatorOverDds, GivenBlindFramesThenTheCameraIsReportedBlindAfterHalfASecondOfThemAndClearedWhenItSees) {
  ASSERT_GE(states_.wait_since(mesh::wall_now_s() + 0.5, 5).size(), 5u) << "no states before the test";
  for (const auto& [stamp, s] : states_.since(0.0)) EXPECT_EQ(s.blind_cameras, 0u) << "lit frames, stamp " << stamp;
  blind_ = true;
  const auto reported = states_.wait_first([](const State& s) { return s.blind_cameras == 1u; });
  ASSERT_TRUE(reported.has_value()) << "the forward camera was never reported blind";
  const double t0 = first_blind_s_.load();
  ASSERT_GT(t0, 0.0);
  // Judged from the frames' stamps: no state stamped before t0 + camera_blind_after_s has it.
  for (const auto& [stamp, s] : states_.since(0.0)) {
    if (s.blind_cameras != 0u) {
      EXPECT_GE(stamp, t0 + 0.5 - 1e-6) << "reported blind before 0.5 s of blind frames";
    }
  }
  blind_ = false;
  const double lit_again = mesh::wall_now_s();
  bool seen_clear = false;
  for (int k = 0; k < 500 && !seen_clear; ++k) {
    for (const auto& [stamp, s] : states_.since(lit_again)) seen_clear = seen_clear || s.blind_cameras == 0u;
    if (!seen_clear) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(seen_clear) << "a frame that sees must clear it";
}

TEST_F(EstimatorOverDds, GivenFarFutureStampsThenItStaysUpCountsThemAndEstimatesFromGenuineInput) {
  ASSERT_GE(states_.wait_since(mesh::wall_now_s() + 0.5, 5).size(), 5u) << "no states before the test";
  hostile_.request();
  const double resumed = hostile_.wait_done();  // genuine samples follow at once, every 1/60 s
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_TRUE(bed_->service().alive()) << "a far-future stamp stopped the estimator";
  const auto after = states_.since(resumed);
  ASSERT_FALSE(after.empty()) << "no relative states from genuine input after the hostile samples";
  // States carry their input's stamp: the first is from a genuine sample of the first 0.2 s
  // after the burst, none carries a hostile stamp, and drone2 stays tracked where it is.
  EXPECT_LE(after.front().first - resumed, 0.2);
  for (const auto& [stamp, s] : after) EXPECT_LT(stamp, resumed + 30.0) << "a state stamped with a hostile stamp";
  EXPECT_TRUE(after.back().second.drone2_tracked);
  EXPECT_NEAR(after.back().second.p_x_m, 3.0, 0.5);
  const auto stopped = bed_->service().stop();
  EXPECT_TRUE(stopped.clean) << "the estimator must exit cleanly on SIGTERM";
  const auto c = peer::counters_of(stopped.out, "estimator");
  ASSERT_TRUE(c.has_value()) << stopped.out;
  // Each counted by the node: 3 inputs x (1 + kBurst) ahead of its clock; none reached the filter.
  EXPECT_GE(c->get("dropped_stamp_ahead").value_or(-1), 3 * (1 + kBurst)) << stopped.out;
  EXPECT_EQ(c->get("rejected_time_jump").value_or(-1), 0) << stopped.out;
  EXPECT_EQ(c->get("inbox_dropped").value_or(-1), 0) << stopped.out;
}

}  // namespace
