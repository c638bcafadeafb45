// The mesh and the in-process runner hand the estimator's states to the avoidance the same
// way: what the avoidance decodes from relative_states equals node::to_relative_states of the
// estimator's snapshot (what the runner hands over directly).
#include <gtest/gtest.h>

#include "orcamesh/node/relative_states.hpp"
#include "orcamesh/wire/relative_states.hpp"

namespace orcamesh::wire {
namespace {

TEST(WireHandover, TheDecodedRelativeStatesEqualTheRunnersHandOver) {
  estimation::Snapshot s;
  s.stamp_s = 1765900000.123456;
  for (int k = 0; k < 3; ++k) {
    estimation::RelativeState t;
    t.drone = "drone" + std::to_string(k + 2);
    t.p_rel_world_m = estimation::Vec3(1.5 * k + 0.25, -0.5 * k, 0.125);
    t.v_rel_world_mps = estimation::Vec3(-1.0, 0.0625 * k, 0.0);
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) t.covariance(i, j) = (i == j ? 0.01 * (i + 1) : 0.001 * (i + j)) + 0.0001 * k;
    }
    t.status = k == 1 ? estimation::TrackStatus::kCoasting : estimation::TrackStatus::kTracked;
    t.age_s = 0.05 * k;
    t.born_s = s.stamp_s - 2.0;
    s.tracks.push_back(t);
  }
  s.blind_cameras = 0b100;  // a back-lit right camera
  const avoidance::RelativeStates direct = node::to_relative_states(s);
  const Decoded<avoidance::RelativeStates> wire = decode_relative_states(encode_relative_states(s, "drone1"));
  ASSERT_TRUE(wire) << wire.reason();
  EXPECT_NEAR(wire->stamp_s, direct.stamp_s, 2e-7);  // nanosecond stamps through a double
  EXPECT_EQ(direct.blind_cameras, 0b100u);
  EXPECT_EQ(wire->blind_cameras, direct.blind_cameras);
  ASSERT_EQ(wire->tracks.size(), direct.tracks.size());
  for (std::size_t k = 0; k < direct.tracks.size(); ++k) {
    const avoidance::RelativeTrack& a = wire->tracks[k];
    const avoidance::RelativeTrack& b = direct.tracks[k];
    EXPECT_EQ(a.drone, b.drone);
    EXPECT_EQ(a.p_rel_world_m, b.p_rel_world_m);
    EXPECT_EQ(a.v_rel_world_mps, b.v_rel_world_mps);
    EXPECT_EQ(a.covariance, b.covariance);
    EXPECT_EQ(a.coasting, b.coasting);
    EXPECT_EQ(a.age_s, b.age_s);
  }
}

}  // namespace
}  // namespace orcamesh::wire
