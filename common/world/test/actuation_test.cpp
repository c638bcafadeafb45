// The vehicle's fixed actuation delay: a command (velocity or yaw rate) takes effect at the
// step nearest its stamp + dynamics.actuation_delay_s whenever it arrives within that budget,
// so how long the delivery took changes nothing; later ones take effect at once and are
// counted; older stamps are refused.
#include <gtest/gtest.h>

#include <functional>

#include "orcamesh/world/world.hpp"
#include "quiet_world.hpp"

namespace orcamesh::world {
namespace {

constexpr double kH = 1.0 / 600.0;  // the default physics step

Scenario one_quiet_drone(double actuation_delay_s) {
  Scenario s = testing::quiet_single();
  s.dynamics.actuation_delay_s = actuation_delay_s;
  return s;
}

// Flies 1 s: every 20 steps a velocity and a yaw-rate command stamped now, handed to the world
// `arrival_steps` steps later (the delivery's time); returns the final true position and yaw.
Eigen::Vector4d fly(double actuation_delay_s, const std::function<int(int)>& arrival_steps, World* out = nullptr) {
  World w(one_quiet_drone(actuation_delay_s));
  struct Pending {
    int due_step;
    double stamp_s;
    Vec3 v;
    double yaw_rate_radps;
  };
  std::vector<Pending> in_flight;
  for (int k = 0; k < 600; ++k) {
    if (k % 20 == 0) {
      const double speed = 0.2 * static_cast<double>(k / 20 % 5);
      in_flight.push_back({k + arrival_steps(k), w.time(), Vec3(speed, -0.5 * speed, 0.1), 0.4 * static_cast<double>(k / 20 % 3)});
    }
    for (const Pending& p : in_flight) {
      if (p.due_step == k) {
        EXPECT_EQ(w.set_command(0, p.stamp_s, p.v), CommandOutcome::accepted);
        EXPECT_EQ(w.set_yaw_rate_command(0, p.stamp_s, p.yaw_rate_radps), CommandOutcome::accepted);
      }
    }
    w.step(kH);
  }
  const DroneTruth s = w.truth()[0];
  if (out) *out = std::move(w);
  return {s.p_world_m.x(), s.p_world_m.y(), s.p_world_m.z(), s.yaw_rad};
}

TEST(Actuation, DeliveryTimeWithinTheBudgetChangesNothing) {
  // 10 ms = 6 steps of budget; deliveries of 0 to 5 steps, varying command to command, fly
  // exactly the flight of instant delivery.
  // The same holds for the yaw rate.
  const Eigen::Vector4d instant = fly(0.01, [](int) { return 0; });
  const Eigen::Vector4d jittered = fly(0.01, [](int k) { return (k * 7 / 20) % 6; });
  EXPECT_EQ(instant, jittered);
  World w(one_quiet_drone(0.01));
  fly(0.01, [](int k) { return (k * 7 / 20) % 6; }, &w);
  EXPECT_EQ(w.late_commands(), 0u);
  EXPECT_GT(instant.head<3>().norm(), 0.05);  // it moved and turned: the commands did something
  EXPECT_GT(instant[3], 0.1);  // rates of 0, 0.4 and 0.8 rad/s for 1 s turn it left
}

TEST(Actuation, WithoutABudgetTheDeliveryTimeShowsInTheFlight) {
  // The same deliveries with no actuation delay: each command acts when it arrives.
  const Eigen::Vector4d instant = fly(0.0, [](int) { return 0; });
  const Eigen::Vector4d jittered = fly(0.0, [](int k) { return (k * 7 / 20) % 6; });
  EXPECT_NE(instant.head<3>(), jittered.head<3>());
  EXPECT_NE(instant[3], jittered[3]);
}

TEST(Actuation, ACommandActsAtItsStampPlusTheDelayAndNotBefore) {
  World w(one_quiet_drone(0.01));
  w.step(0.1);
  const double stamp = w.time();
  ASSERT_EQ(w.set_command(0, stamp, Vec3(1.0, 0.0, 0.0)), CommandOutcome::accepted);
  // Before stamp + 10 ms the drone still hovers (no command in effect yet).
  while (w.time() + 0.5 * kH < stamp + 0.01) {
    w.step(kH);
    EXPECT_TRUE(w.truth()[0].hovering) << w.time() - stamp;
    EXPECT_EQ(w.truth()[0].pitch_rad, 0.0) << w.time() - stamp;
  }
  w.step(kH);  // the step from stamp + 10 ms uses it
  EXPECT_FALSE(w.truth()[0].hovering);
  EXPECT_NE(w.truth()[0].pitch_rad, 0.0);
  EXPECT_EQ(w.late_commands(), 0u);
}

TEST(Actuation, AStampRoundedByAClockConversionActsAtTheSameStep) {
  // The mesh's stamps come back from wall time with about 1e-7 s of rounding either way.
  auto pitch_after = [](double noise_s) {
    World w(one_quiet_drone(0.01));
    w.step(0.1);
    w.set_command(0, w.time() + noise_s, Vec3(1.0, 0.0, 0.0));
    for (int k = 0; k < 7; ++k) w.step(kH);
    return w.truth()[0].pitch_rad;
  };
  EXPECT_EQ(pitch_after(0.0), pitch_after(2e-7));
  EXPECT_EQ(pitch_after(0.0), pitch_after(-2e-7));
}

TEST(Actuation, ACommandLaterThanItsActuationTimeActsAtTheNextStepAndIsCounted) {
  World w(one_quiet_drone(0.01));
  w.step(0.1);
  const double stamp = w.time();
  w.step(0.02);  // delivered 20 ms after its stamp: 10 ms late
  ASSERT_EQ(w.set_command(0, stamp, Vec3(1.0, 0.0, 0.0)), CommandOutcome::accepted);
  EXPECT_EQ(w.late_commands(), 1u);
  w.step(kH);
  EXPECT_FALSE(w.truth()[0].hovering);
}

TEST(Actuation, AnOlderStampThanOneTakenIsRefusedAndTheSameStampTakesTheLastOne) {
  World w(one_quiet_drone(0.01));
  w.step(0.1);
  const double t = w.time();
  ASSERT_EQ(w.set_command(0, t, Vec3(1.0, 0.0, 0.0)), CommandOutcome::accepted);
  EXPECT_EQ(w.set_command(0, t - kH, Vec3(-1.0, 0.0, 0.0)), CommandOutcome::rejected_out_of_order);
  EXPECT_EQ(w.rejected_commands(), 1u);
  ASSERT_EQ(w.set_command(0, t, Vec3(0.0, 1.0, 0.0)), CommandOutcome::accepted);  // same stamp: replaces
  w.step(0.01 + kH);
  EXPECT_EQ(w.truth()[0].pitch_rad, 0.0);  // nothing along x
  EXPECT_NE(w.truth()[0].roll_rad, 0.0);   // along y
  // Also once it is in effect: an older stamp is refused.
  EXPECT_EQ(w.set_command(0, t - 0.05, Vec3(-1.0, 0.0, 0.0)), CommandOutcome::rejected_out_of_order);
  EXPECT_EQ(w.rejected_commands(), 2u);
}

TEST(Actuation, AYawRateCommandActsAtItsStampPlusTheDelayAndNotBeforeAsAVelocityCommandDoes) {
  World w(one_quiet_drone(0.01));
  w.step(0.1);
  const double stamp = w.time();
  ASSERT_EQ(w.set_yaw_rate_command(0, stamp, 0.5), CommandOutcome::accepted);
  while (w.time() + 0.5 * kH < stamp + 0.01) {
    w.step(kH);
    EXPECT_EQ(w.truth()[0].yaw_rad, 0.0) << w.time() - stamp;
    EXPECT_EQ(w.truth()[0].omega_body_radps.z(), 0.0) << w.time() - stamp;
  }
  w.step(kH);  // the step from stamp + 10 ms turns
  EXPECT_GT(w.truth()[0].omega_body_radps.z(), 0.0);
  EXPECT_EQ(w.late_yaw_rate_commands(), 0u);
}

TEST(Actuation, AYawRateCommandLateOrOutOfOrderIsCountedLikeAVelocityCommand) {
  World w(one_quiet_drone(0.01));
  w.step(0.1);
  const double stamp = w.time();
  w.step(0.02);  // delivered 20 ms after its stamp: 10 ms late
  ASSERT_EQ(w.set_yaw_rate_command(0, stamp, 0.5), CommandOutcome::accepted);
  EXPECT_EQ(w.late_yaw_rate_commands(), 1u);
  EXPECT_EQ(w.set_yaw_rate_command(0, stamp - kH, -0.5), CommandOutcome::rejected_out_of_order);
  EXPECT_EQ(w.rejected_yaw_rate_commands(), 1u);
  // Counted in the yaw-rate channel only: the velocity channel's counters are untouched.
  EXPECT_EQ(w.late_commands(), 0u);
  EXPECT_EQ(w.rejected_commands(), 0u);
  // The channels are judged apart: a velocity command of the older stamp is still the first.
  EXPECT_EQ(w.set_command(0, stamp - kH, Vec3(0.1, 0.0, 0.0)), CommandOutcome::accepted);
  w.step(kH);
  EXPECT_GT(w.truth()[0].omega_body_radps.z(), 0.0);
}

}  // namespace
}  // namespace orcamesh::world
