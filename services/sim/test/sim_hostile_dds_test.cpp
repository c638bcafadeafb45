// orcamesh_sim over real DDS (localhost mode, a domain of this test): a peer plays drone1's
// avoidance, commanding it on rt/drone1/cmd_velocity with the world's own stamps (the newest
// motion-capture stamp, as a command carries its image's stamp), and watches drone1 in the
// motion-capture truth. Commands stamped ahead of the world's clock or not finite are counted
// and dropped; the next genuine command moves the drone, judged from the mocap frames' stamps.
#include <atomic>
#include <cmath>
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

using TwistT = geometry_msgs::msg::TwistStampedPubSubType;
using MocapT = orcamesh_msgs::msg::MocapFramePubSubType;

constexpr int kBurst = 20;
constexpr double kCommandVx = 0.5;  // m/s: the genuine command

struct Velocity {
  double x = 0.0, y = 0.0;
};

class SimOverDds : public ::testing::Test {
 protected:
  void SetUp() override {
    bed_.emplace(std::vector<std::string>{ORCAMESH_SERVICE_EXE, "--scenario", ORCAMESH_SCENARIO, "--duration", "0"}, ORCAMESH_QOS_FILE,
                 "sim_test_peer");
    cmd_ = bed_->peer().make_writer<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control);
    mesh::ReaderHandlers<orcamesh_msgs::msg::MocapFrame> h;
    h.on_sample = [this](const orcamesh_msgs::msg::MocapFrame& f, const mesh::SampleMeta&) {
      const double stamp = mesh::to_seconds(f.header().stamp());
      world_stamp_s_ = stamp;
      for (const auto& b : f.bodies()) {
        if (b.name() == "drone1") drone1_.add(stamp, {b.v_world().x(), b.v_world().y()});
      }
    };
    mocap_ = bed_->peer().make_reader<MocapT>(mesh::topics::mocap, mesh::QosKind::control, std::move(h), {},
                                        mesh::topics::world);
    avoidance_.emplace(1.0 / 30.0, [this] {
      if (hostile_.exchange(false)) send_hostile();
      const double stamp = world_stamp_s_;
      if (commanding_ && stamp > 0.0) {
        cmd_.write(peer::velocity(stamp, kCommandVx, 0.0, 0.0));
        if (first_command_s_ == 0.0) first_command_s_ = stamp;
      }
    });
  }

  void TearDown() override { avoidance_.reset(); }

  /// On the peer's thread, before its next genuine command: a NaN command, then a command at
  /// every hostile stamp, each with a velocity no genuine one has.
  void send_hostile() {
    auto nan = peer::velocity(world_stamp_s_, std::nan(""), 0.0, 0.0);
    cmd_.write(nan);
    // A twist that is not a velocity and a yaw rate: the whole sample is refused, its velocity too.
    auto roll = peer::velocity(world_stamp_s_, 0.0, 1.5, 0.0);
    roll.twist().angular().x(1.0);
    cmd_.write(roll);
    for (const auto& stamp : peer::hostile_stamps(mesh::wall_now_s(), kBurst)) {
      auto c = peer::velocity(0.0, 0.0, 1.5, 0.0);
      c.header().stamp(stamp);
      cmd_.write(c);
    }
    commanding_ = true;
  }

  std::optional<peer::TestBed> bed_;
  mesh::Writer<TwistT> cmd_;
  mesh::Reader<MocapT> mocap_;
  peer::Received<Velocity> drone1_;  // drone1's true velocity by mocap stamp (world clock)
  std::atomic<double> world_stamp_s_{0.0};
  std::atomic<bool> hostile_{false}, commanding_{false};
  std::atomic<double> first_command_s_{0.0};
  std::optional<peer::Ticker> avoidance_;
};

TEST_F(SimOverDds, GivenHostileCommandsThenItStaysUpCountsEachAndTheNextGenuineCommandMovesTheDrone) {
  ASSERT_GE(drone1_.wait_since(0.0, 50).size(), 50u) << "no motion capture from the simulator";
  for (int i = 0; i < 100 && cmd_.stats().matched < 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(cmd_.stats().matched, 1) << "the simulator's command reader did not match";
  hostile_ = true;
  while (first_command_s_ == 0.0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const double commanded = first_command_s_;  // world stamp of the first genuine command
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_TRUE(bed_->service().alive()) << "a hostile command stopped the simulator";
  const auto before = drone1_.since(commanded - 1.0);
  ASSERT_FALSE(before.empty());
  const Velocity v0 = before.front().second;  // hovering (it drifts a little in the gusts)
  const auto after = drone1_.since(commanded);
  ASSERT_GE(after.size(), 50u) << "motion capture stopped";
  // The first frame in which drone1 speeds up forward (tilt lag 0.1 s, about 2 m/s^2: some
  // 0.08 m/s after 0.2 s) is within 0.2 s of world time of the command's stamp; it never
  // moves sideways (the hostile velocity) and keeps following the command.
  std::optional<double> moving;
  for (const auto& [stamp, v] : after) {
    EXPECT_LT(std::abs(v.y - v0.y), 0.15) << "drone1 took a hostile command at " << stamp;
    if (!moving && v.x - v0.x > 0.02) moving = stamp;
  }
  ASSERT_TRUE(moving.has_value()) << "the genuine command never moved drone1";
  EXPECT_LE(*moving - commanded, 0.2);
  EXPECT_GT(after.back().second.x - v0.x, 0.2) << "drone1 did not follow the genuine command";
  const auto stopped = bed_->service().stop();
  EXPECT_TRUE(stopped.clean) << "the simulator must exit cleanly on SIGTERM";
  // Each refused at reception: the NaN command, the one with angular.x set and the 1 + kBurst
  // stamped ahead; none reached the world, which refuses nothing genuine.
  const auto rejected = peer::field_of(stopped.out, "sim_time_s=", "rejected_samples");
  ASSERT_TRUE(rejected.has_value()) << stopped.out;
  EXPECT_GE(*rejected, 1 + 1 + 1 + kBurst) << stopped.out;
  EXPECT_EQ(peer::field_of(stopped.out, "sim_time_s=", "rejected_commands"), 0.0) << stopped.out;
}

}  // namespace
