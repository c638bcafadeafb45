// Vehicle dynamics: the step response of the closed-loop AR.Drone model, its limits, the
// command timeout, the ground, and refused commands.
#include <gtest/gtest.h>

#include <cmath>

#include "orcamesh/world/world.hpp"
#include "quiet_world.hpp"

namespace orcamesh::world {
namespace {

using testing::quiet_single;

TEST(Dynamics, HorizontalStepIsTrackedWithLagAndNoSteadyStateError) {
  World w(quiet_single());
  const double dt = 1.0 / 600.0;
  double t63 = -1.0;
  double v_at_100ms = -1.0;
  double max_tilt = 0.0;
  for (int k = 0; k < 600 * 8; ++k) {
    w.set_command(0, w.time(), Vec3(1.0, 0.0, 0.0));
    w.step(dt);
    const DroneTruth& s = w.truth()[0];
    if (std::abs(w.time() - 0.1) < 0.5 * dt) v_at_100ms = s.v_world_mps.x();
    if (t63 < 0.0 && s.v_world_mps.x() >= 0.632) t63 = w.time();
    max_tilt = std::max({max_tilt, std::abs(s.pitch_rad), std::abs(s.roll_rad)});
  }
  const DroneTruth& s = w.truth()[0];
  // Not instantaneous: attitude lag and the tilt limit (g tan 12 deg ~ 2.1 m/s^2).
  EXPECT_LT(v_at_100ms, 0.2);
  EXPECT_GT(t63, 0.4);
  EXPECT_LT(t63, 1.2);
  EXPECT_LE(max_tilt, 0.21 + 1e-9);
  EXPECT_NEAR(s.v_world_mps.x(), 1.0, 0.01);
  EXPECT_NEAR(s.v_world_mps.y(), 0.0, 1e-6);
  EXPECT_NEAR(s.p_world_m.z(), 2.0, 0.01);  // altitude held
  EXPECT_FALSE(s.hovering);
}

TEST(Dynamics, AccelerationNeverExceedsTheTiltLimit) {
  World w(quiet_single());
  const double dt = 1.0 / 600.0;
  double prev = 0.0;
  double max_acc = 0.0;
  for (int k = 0; k < 600 * 3; ++k) {
    w.set_command(0, w.time(), Vec3(3.0, 0.0, 0.0));
    w.step(dt);
    const double v = w.truth()[0].v_world_mps.x();
    max_acc = std::max(max_acc, (v - prev) / dt);
    prev = v;
  }
  EXPECT_LE(max_acc, 9.81 * std::tan(0.21) * 1.01);
  EXPECT_GT(max_acc, 9.81 * std::tan(0.21) * 0.7);  // it does saturate on a big step
}

TEST(Dynamics, VerticalStepFollowsFirstOrderWithTheVerticalTimeConstant) {
  World w(quiet_single());
  const double dt = 1.0 / 600.0;
  for (int k = 0; k < 420; ++k) {  // 0.7 s = one time constant
    w.set_command(0, w.time(), Vec3(0.0, 0.0, 0.5));
    w.step(dt);
  }
  EXPECT_NEAR(w.truth()[0].v_world_mps.z(), 0.5 * (1.0 - std::exp(-1.0)), 0.01);
}

TEST(Dynamics, VehicleHoversAfterTheCommandTimeout) {
  World w(quiet_single());
  w.set_command(0, 0.0, Vec3(1.0, 0.0, 0.0));
  w.step(0.4);  // within the 0.5 s timeout: accelerating
  EXPECT_GT(w.truth()[0].v_world_mps.x(), 0.2);
  EXPECT_FALSE(w.truth()[0].hovering);
  w.step(0.2);
  EXPECT_TRUE(w.truth()[0].hovering);
  w.step(4.0);
  EXPECT_NEAR(w.truth()[0].v_world_mps.norm(), 0.0, 0.02);
}

TEST(Dynamics, NoCommandMeansHoverInPlace) {
  World w(quiet_single());
  w.step(5.0);
  EXPECT_NEAR((w.truth()[0].p_world_m - Vec3(0, 0, 2)).norm(), 0.0, 1e-9);
}

TEST(Dynamics, GroundStopsDescent) {
  World w(quiet_single());
  for (int k = 0; k < 600; ++k) {
    w.set_command(0, w.time(), Vec3(0.0, 0.0, -5.0));
    w.step(0.01);
  }
  EXPECT_GE(w.truth()[0].p_world_m.z(), 0.0);
  EXPECT_NEAR(w.truth()[0].p_world_m.z(), 0.0, 1e-9);
}

TEST(Dynamics, NonFiniteCommandsAreCountedAndDropped) {
  World w(quiet_single());
  w.set_command(0, 0.0, Vec3(0.5, 0.0, 0.0));
  EXPECT_EQ(w.set_command(0, 0.0, Vec3(NAN, 0.0, 0.0)), CommandOutcome::rejected_non_finite);
  EXPECT_EQ(w.set_command(0, INFINITY, Vec3(0.0, 0.0, 0.0)), CommandOutcome::rejected_non_finite);
  EXPECT_EQ(w.set_command(5, 0.0, Vec3(0.0, 0.0, 0.0)), CommandOutcome::rejected_bad_index);
  EXPECT_EQ(w.rejected_commands(), 3u);
  w.step(0.3);
  EXPECT_TRUE(w.truth()[0].v_world_mps.allFinite());
  EXPECT_GT(w.truth()[0].v_world_mps.x(), 0.05);  // the good command still stands
  EXPECT_THROW(w.step(-1.0), std::invalid_argument);
  EXPECT_THROW(w.step(NAN), std::invalid_argument);
}

TEST(Dynamics, GustsPushAHoveringDronePartlyAgainstItsVelocityLoop) {
  // Steady state under a constant wind w: v = drag * w / (k_v + drag) ~ 0.29 w. With an OU
  // gust the velocity wanders with a fraction of the gust's spread; without gusts it is still.
  Scenario s = quiet_single();
  s.gusts.sigma_mps = 0.3;
  World w(s);
  double sum_sq = 0.0;
  int n = 0;
  for (int k = 0; k < 6000; ++k) {  // 60 s
    w.step(0.01);
    if (k > 500) {
      sum_sq += w.truth()[0].v_world_mps.squaredNorm();
      ++n;
    }
  }
  const double rms = std::sqrt(sum_sq / n);  // over both horizontal axes
  EXPECT_GT(rms, 0.05 * 0.3);
  EXPECT_LT(rms, 0.6 * 0.3 * std::sqrt(2.0));
  EXPECT_GT((w.truth()[0].p_world_m - Vec3(0, 0, 2)).norm(), 0.01);  // it drifted
  EXPECT_NEAR(w.truth()[0].p_world_m.z(), 2.0, 0.02);               // but held altitude
}

TEST(Dynamics, YawBiasOfTheHeadingEstimateRotatesTheFlownDirection) {
  // The controller reads commands in world-aligned axes with its *own* yaw estimate; with a
  // heading error the vehicle flies off the commanded direction by that error (as a real one).
  Scenario s = quiet_single();
  s.odometry.yaw_bias_sigma_rad = 0.2;
  s.odometry.yaw_bias_time_s = 1e4;  // nearly constant over the run
  World w(s);
  for (int k = 0; k < 600; ++k) {
    w.set_command(0, w.time(), Vec3(1.0, 0.0, 0.0));
    w.step(0.01);
  }
  const Vec3 v = w.truth()[0].v_world_mps;
  const double heading_error = std::atan2(v.y(), v.x());
  const OdometrySample& o = w.odometry(0);
  const double yaw_est = geometry::yaw_of(o.q_world_body_est);
  // The flown direction error is minus the yaw-estimate error (within odometry noise).
  EXPECT_GT(std::abs(heading_error), 0.01);
  EXPECT_NEAR(heading_error, -(yaw_est - w.truth()[0].yaw_rad), 0.02);
  // And the drone's own world-aligned velocity estimate still says it flies the command.
  EXPECT_NEAR(o.v_world_est_mps.x(), 1.0, 0.12);
  EXPECT_NEAR(o.v_world_est_mps.y(), 0.0, 0.12);
}

}  // namespace
}  // namespace orcamesh::world
