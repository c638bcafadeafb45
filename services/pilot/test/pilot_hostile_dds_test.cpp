// orcamesh_pilot over real DDS (localhost mode, a domain of this test): a peer plays the world's
// motion capture (100 Hz, stamped with the wall clock as real motion capture is) and reads
// drone1's preferred velocity (head_on.yaml: straight ahead at 0.7 m/s once the operator's
// second has passed). Frames stamped ahead of the wall clock are counted and refused; the
// operator flies on, judged from the samples' own stamps (the world's clock).
#include <algorithm>
#include <atomic>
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

using MocapT = orcamesh_msgs::msg::MocapFramePubSubType;
using TwistT = geometry_msgs::msg::TwistStampedPubSubType;

constexpr int kBurst = 20;

struct Sample {
  double vx = 0.0;
  double written_s = 0.0;  // the pilot's wall clock when it wrote the sample
};

class PilotOverDds : public ::testing::Test {
 protected:
  void SetUp() override {
    bed_.emplace(std::vector<std::string>{ORCAMESH_SERVICE_EXE, "--scenario", ORCAMESH_SCENARIO, "--drone", "drone1",
                                              "--rate", "20"}, ORCAMESH_QOS_FILE,
                 "pilot_test_peer");
    mocap_ = bed_->peer().make_writer<MocapT>(mesh::topics::mocap, mesh::QosKind::control, {}, {}, mesh::topics::world);
    mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> h;
    h.on_sample = [this](const geometry_msgs::msg::TwistStamped& t, const mesh::SampleMeta& meta) {
      preferred_.add(mesh::to_seconds(t.header().stamp()), {t.twist().linear().x(), meta.source_time_s});
    };
    pref_ = bed_->peer().make_reader<TwistT>(mesh::topics::preferred_velocity, mesh::QosKind::control, std::move(h));
    world_.emplace(0.01, [this] {
      if (hostile_.take()) send_hostile();
      mocap_.write(peer::mocap_frame(mesh::wall_now_s()));
    });
  }

  void TearDown() override { world_.reset(); }

  /// On the peer's thread, before its next genuine frame: a frame at every hostile stamp.
  void send_hostile() {
    for (const auto& stamp : peer::hostile_stamps(mesh::wall_now_s(), kBurst)) {
      auto f = peer::mocap_frame(0.0);
      f.header().stamp(stamp);
      mocap_.write(f);
    }
    hostile_.done(mesh::wall_now_s());
  }

  bool operator_flying() const {
    const auto got = preferred_.since(0.0);
    return !got.empty() && got.back().second.vx > 0.3;
  }

  std::optional<peer::TestBed> bed_;
  mesh::Writer<MocapT> mocap_;
  mesh::Reader<TwistT> pref_;
  peer::Received<Sample> preferred_;  // by stamp (the world's clock)
  peer::OneShot hostile_;
  std::optional<peer::Ticker> world_;
};

TEST_F(PilotOverDds, GivenFramesStampedFarAheadThenItStaysUpCountsEachAndTheOperatorFliesOn) {
  // The operator sets off one second (of the world's clock) after the first frame it sees.
  for (int i = 0; i < 500 && !operator_flying(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(operator_flying()) << "the operator has not set off";
  hostile_.request();
  const double resumed = hostile_.wait_done();  // genuine frames follow at once, every 10 ms
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_TRUE(bed_->service().alive()) << "a hostile motion-capture stamp stopped the pilot";
  const auto after = preferred_.since(resumed);
  ASSERT_FALSE(after.empty()) << "no preferred velocity after the hostile frames";
  // Samples carry the view's stamp. The pilot acts on the newest frame it holds, so the first
  // sample after the burst is of a genuine frame at most 0.2 s older than its writing, and
  // within 0.2 s of the burst unless the pilot itself first ran later (a stall of this machine,
  // which its write time shows). None carries a hostile stamp, and the operator's script goes
  // on (a clock re-anchored on the hostile frames restarts it: zero for a second).
  const auto& [first_stamp, first] = after.front();
  EXPECT_GE(first_stamp, first.written_s - 0.2);
  EXPECT_LE(first_stamp - resumed, std::max(0.2, first.written_s - resumed));
  for (const auto& [stamp, sample] : after) {
    EXPECT_LT(stamp, resumed + 30.0) << "a sample stamped with a hostile stamp";
    EXPECT_NEAR(sample.vx, 0.7, 0.25) << "stamped " << stamp;
  }
  const auto stopped = bed_->service().stop();
  EXPECT_TRUE(stopped.clean) << "the pilot must exit cleanly on SIGTERM";
  const auto c = peer::counters_of(stopped.out, "pilot");
  ASSERT_TRUE(c.has_value()) << stopped.out;
  EXPECT_GE(c->get("rejected_samples").value_or(-1), 1 + kBurst) << stopped.out;
  EXPECT_EQ(c->get("clock_resets").value_or(-1), 0) << stopped.out;
}

}  // namespace
