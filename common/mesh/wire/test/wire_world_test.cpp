// orcamesh::wire_world: the world's messages (motion capture, the simulator's odometry and
// camera info), encode and decode side by side, with the mesh's validator. No DDS traffic.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "orcamesh/mesh/validate.hpp"
#include "orcamesh/wire/bounds.hpp"
#include "orcamesh/wire/camera_info.hpp"
#include "orcamesh/wire/odometry.hpp"
#include "orcamesh/wire/time.hpp"
#include "orcamesh/wire/world.hpp"

namespace wire = orcamesh::wire;
namespace mesh = orcamesh::mesh;
namespace world = orcamesh::world;

namespace {

constexpr double kEpoch_s = 1700000000.0;
const mesh::ValidationContext kWorld{"world"};

world::MocapFrame frame(int n) {
  world::MocapFrame f;
  f.stamp_s = 12.25;
  for (int i = 0; i < n; ++i) {
    world::MocapFrame::Body b;
    b.p_world_m = world::Vec3(1.0 * i, -0.5 * i, 2.0);
    b.v_world_mps = world::Vec3(0.5, 0.25 * i, 0.0);
    b.q_world_body = world::Quat(Eigen::AngleAxisd(0.3 * i, world::Vec3::UnitZ()));
    b.omega_body_radps = world::Vec3(0.0, 0.0, 0.125 * i);
    f.bodies.push_back(b);
  }
  return f;
}

std::vector<std::string> names(int n) {
  std::vector<std::string> v;
  for (int i = 1; i <= n; ++i) v.push_back("drone" + std::to_string(i));
  return v;
}

TEST(WireMocap, RoundTrip_GivesTheSameBodiesNamesAndStamp) {
  const world::MocapFrame f = frame(3);
  const auto m = wire::encode_mocap(f, names(3), "sim", kEpoch_s);
  EXPECT_EQ(mesh::check(m, kWorld), std::nullopt);
  EXPECT_NEAR(wire::to_seconds(m.header().stamp()), kEpoch_s + f.stamp_s, 1e-6);
  const auto d = wire::decode_mocap(wire::encode_mocap(f, names(3)));  // epoch 0: the stamp is f's
  ASSERT_TRUE(d) << d.reason();
  EXPECT_EQ(d->source, "sim");
  EXPECT_EQ(d->names, names(3));
  EXPECT_EQ(d->frame.stamp_s, f.stamp_s);
  EXPECT_EQ(d->frame.seq, 0u);
  ASSERT_EQ(d->frame.bodies.size(), f.bodies.size());
  for (std::size_t i = 0; i < f.bodies.size(); ++i) {
    EXPECT_EQ(d->frame.bodies[i].p_world_m, f.bodies[i].p_world_m);
    EXPECT_EQ(d->frame.bodies[i].v_world_mps, f.bodies[i].v_world_mps);
    EXPECT_EQ(d->frame.bodies[i].q_world_body.coeffs(), f.bodies[i].q_world_body.coeffs());
    EXPECT_EQ(d->frame.bodies[i].omega_body_radps, f.bodies[i].omega_body_radps);
  }
}

TEST(WireMocap, RepeatedOrInvalidNamesOrTooManyBodies_RefusedAndEncodeThrows) {
  const auto good = wire::encode_mocap(frame(2), names(2));
  auto twice = good;
  twice.bodies()[1].name("drone1");
  auto invalid = good;
  invalid.bodies()[0].name("Drone 1");
  auto too_long = good;
  too_long.bodies()[0].name(std::string(33, 'd'));
  auto many = good;
  many.bodies().resize(wire::kMaxMocapBodies + 1, good.bodies()[0]);
  auto source = good;
  source.source(std::string(33, 's'));
  auto nan = good;
  nan.bodies()[1].v_world().y(std::numeric_limits<double>::quiet_NaN());
  for (const auto* b : {&twice, &invalid, &too_long, &many, &source, &nan}) EXPECT_NE(mesh::check(*b, kWorld), std::nullopt);
  for (const auto* b : {&twice, &invalid, &too_long, &many}) EXPECT_NO_THROW(EXPECT_FALSE(wire::decode_mocap(*b)));
  EXPECT_THROW(wire::encode_mocap(frame(2), {"drone1", "drone1"}), std::invalid_argument);
  EXPECT_THROW(wire::encode_mocap(frame(2), names(1)), std::invalid_argument);
  EXPECT_THROW(wire::encode_mocap(frame(1), names(1), std::string(33, 's')), std::invalid_argument);
  auto late = frame(1);
  late.stamp_s = std::numeric_limits<double>::infinity();
  EXPECT_THROW(wire::encode_mocap(late, names(1)), std::invalid_argument);
}

TEST(WireSimOdometry, TheSimulatorsSample_DecodesToItsWorldAlignedVelocity) {
  world::OdometrySample o;
  o.stamp_s = 3.5;
  o.q_world_body_est = world::Quat(Eigen::AngleAxisd(0.8, world::Vec3::UnitZ()) *
                                   Eigen::AngleAxisd(0.05, world::Vec3::UnitY()));
  o.v_world_est_mps = world::Vec3(1.2, -0.3, 0.1);
  o.v_body_mps = o.q_world_body_est.conjugate() * o.v_world_est_mps;
  o.p_odom_m = world::Vec3(4.0, 1.0, 2.0);
  world::OdometryParams p;
  const auto m = wire::encode_odometry(o, "drone2", kEpoch_s + o.stamp_s, p, world::Vec3(0.0, 0.0, 0.2));
  EXPECT_EQ(mesh::check(m, mesh::ValidationContext{"drone2"}), std::nullopt);
  EXPECT_EQ(m.pose().covariance()[0], -1.0);
  EXPECT_GT(m.twist().covariance()[0], 0.0);
  EXPECT_EQ(m.twist().twist().angular().z(), 0.2);
  EXPECT_EQ(m.pose().pose().position().x(), 4.0);
  const auto d = wire::decode_odometry(m);
  ASSERT_TRUE(d) << d.reason();
  EXPECT_NEAR(d->stamp_s, kEpoch_s + o.stamp_s, 1e-6);
  EXPECT_NEAR((d->v_world_mps - o.v_world_est_mps).norm(), 0.0, 1e-12);
}

TEST(WireSimCameraInfo, TheSimulatorsIntrinsics_AreTheSameCameraAsTheVisionModels) {
  const world::CameraIntrinsics k = world::CameraIntrinsics::from_hfov(640, 360, 92.0 * M_PI / 180.0);
  const auto m = wire::encode_camera_info(k, kEpoch_s, "drone1");
  EXPECT_EQ(mesh::check(m, mesh::ValidationContext{"drone1"}), std::nullopt);
  const auto d = wire::decode_camera_info(m);
  ASSERT_TRUE(d) << d.reason();
  EXPECT_EQ(d->width_px, k.width_px);
  EXPECT_EQ(d->height_px, k.height_px);
  EXPECT_EQ(d->fx_px, k.fx_px);
  EXPECT_EQ(d->fy_px, k.fy_px);
  EXPECT_EQ(d->cx_px, k.cx_px);
  EXPECT_EQ(d->cy_px, k.cy_px);
}

}  // namespace
