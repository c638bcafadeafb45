// The world as a whole: determinism for a seed, sensor rates and stamps, odometry noise,
// motion capture, collisions with the true ellipsoid geometry.
#include <gtest/gtest.h>

#include <cmath>

#include "orcamesh/world/pilot.hpp"
#include "orcamesh/world/world.hpp"

namespace orcamesh::world {
namespace {

struct Trace {
  std::vector<Vec3> p;
  std::vector<Vec3> odo;
  std::vector<double> image_sums;
  std::vector<std::uint8_t> last_image;
};

Trace run_head_on(std::uint64_t seed, double seconds) {
  World w(head_on_scenario(seed));
  std::vector<std::unique_ptr<Pilot>> pilots;
  for (std::size_t i = 0; i < w.size(); ++i) pilots.push_back(make_scripted_pilot(w.scenario(), i));
  Trace tr;
  cv::Mat img;
  const double dt = 1.0 / 60.0;
  while (w.time() < seconds) {
    for (std::size_t i = 0; i < w.size(); ++i) {
      const Vec3 v = pilots[i]->preferred_velocity({w.time(), &w.mocap().bodies});
      w.set_command(i, w.time(), v);
    }
    const StepReport r = w.step(dt);
    for (std::size_t i = 0; i < w.size(); ++i) {
      tr.p.push_back(w.truth()[i].p_world_m);
      tr.odo.push_back(w.odometry(i).v_heading_mps);
    }
    if (r.camera_ticks > 0) {
      w.render_camera(0, img);
      tr.image_sums.push_back(cv::sum(img)[0]);
    }
  }
  tr.last_image.assign(img.datastart, img.dataend);
  return tr;
}

TEST(World, SameSeedGivesTheSameWorldBitForBit) {
  const Trace a = run_head_on(42, 3.0);
  const Trace b = run_head_on(42, 3.0);
  ASSERT_EQ(a.p.size(), b.p.size());
  for (std::size_t k = 0; k < a.p.size(); ++k) {
    ASSERT_EQ(a.p[k], b.p[k]) << k;
    ASSERT_EQ(a.odo[k], b.odo[k]) << k;
  }
  EXPECT_EQ(a.image_sums, b.image_sums);
  EXPECT_EQ(a.last_image, b.last_image);
}

TEST(World, DifferentSeedsGiveDifferentWorlds) {
  const Trace a = run_head_on(1, 2.0);
  const Trace b = run_head_on(2, 2.0);
  ASSERT_EQ(a.p.size(), b.p.size());
  EXPECT_NE(a.p.back(), b.p.back());
  EXPECT_NE(a.last_image, b.last_image);
}

TEST(World, SensorsTickAtTheirRatesWithExactStamps) {
  World w(head_on_scenario(3));
  int odo = 0, mocap = 0, cam = 0;
  double last_odo_stamp = -1.0;
  for (int k = 0; k < 200; ++k) {  // 2 s in 10 ms steps
    const StepReport r = w.step(0.01);
    odo += r.odometry_ticks;
    mocap += r.mocap_ticks;
    cam += r.camera_ticks;
    if (r.odometry_ticks > 0) {
      if (last_odo_stamp >= 0.0) {
        EXPECT_NEAR(w.odometry(0).stamp_s - last_odo_stamp, r.odometry_ticks / 60.0, 1e-9);
      }
      last_odo_stamp = w.odometry(0).stamp_s;
    }
  }
  EXPECT_NEAR(w.time(), 2.0, 1e-12);
  // Ticks at n / rate for n = 1 .. rate * 2.
  EXPECT_EQ(odo, 120);
  EXPECT_EQ(mocap, 200);
  EXPECT_EQ(cam, 60 * static_cast<int>(w.size()));  // every drone's camera, all at phase 0
  EXPECT_EQ(w.odometry(1).seq, 120u);
  EXPECT_EQ(w.mocap().seq, 200u);
  EXPECT_NEAR(w.mocap().stamp_s, 2.0, 1e-12);
}

TEST(World, CameraPhasesPutEachDronesFramesAtTheirOwnTimes) {
  Scenario s = head_on_scenario(3);
  s.drones[1].camera_phase = 0.5;  // half a period after drone1's
  World w(s);
  const double rate = s.camera.rate_hz;
  std::vector<double> due0, due1;
  int both = 0;
  while (w.time() < 1.0) {
    const StepReport r = w.step(1.0 / s.physics_rate_hz);
    EXPECT_EQ(r.camera_ticks, static_cast<int>(w.camera_due(0)) + static_cast<int>(w.camera_due(1)));
    if (w.camera_due(0)) due0.push_back(w.time());
    if (w.camera_due(1)) due1.push_back(w.time());
    both += w.camera_due(0) && w.camera_due(1);
  }
  ASSERT_EQ(due0.size(), 30u);
  ASSERT_EQ(due1.size(), 29u);  // 1.5/30 .. 29.5/30 s
  EXPECT_EQ(both, 0);
  const double h = 1.0 / s.physics_rate_hz;  // a frame falls due at the first physics step at or after its time
  for (std::size_t k = 0; k < due0.size(); ++k) {
    EXPECT_GE(due0[k] + 1e-9, (static_cast<double>(k) + 1.0) / rate);
    EXPECT_LT(due0[k], (static_cast<double>(k) + 1.0) / rate + h);
  }
  for (std::size_t k = 0; k < due1.size(); ++k) {
    EXPECT_GE(due1[k] + 1e-9, (static_cast<double>(k) + 1.5) / rate);
    EXPECT_LT(due1[k], (static_cast<double>(k) + 1.5) / rate + h);
  }
}

TEST(World, FractionalStepsCarryTheRemainder) {
  World a(head_on_scenario(3));
  World b(head_on_scenario(3));
  for (int k = 0; k < 700; ++k) a.step(0.001);  // smaller than a physics step
  b.step(0.7);
  EXPECT_NEAR(a.time(), b.time(), 1e-12);
  EXPECT_EQ(a.truth()[0].p_world_m, b.truth()[0].p_world_m);
}

TEST(World, OdometryNoiseHasItsConfiguredSpread) {
  Scenario s = head_on_scenario(5);
  s.gusts.sigma_mps = 0.0;
  s.odometry.velocity_bias_sigma_mps = 0.0;
  s.odometry.velocity_noise_mps = 0.05;
  World w(s);
  double sum = 0.0, sum_sq = 0.0;
  int n = 0;
  for (int k = 0; k < 3000; ++k) {
    if (w.step(1.0 / 60.0).odometry_ticks > 0) {
      const double v = w.odometry(0).v_heading_mps.x();
      sum += v;
      sum_sq += v * v;
      ++n;
    }
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.005);
  EXPECT_NEAR(sd, 0.05, 0.005);
}

TEST(World, OdometryBodyVelocityAndDeadReckoningAreConsistent) {
  World w(head_on_scenario(6));
  Vec3 integrated = Vec3::Zero();
  double last = -1.0;
  for (int k = 0; k < 120; ++k) {
    w.set_command(0, w.time(), Vec3(0.6, 0.1, 0.0));
    if (w.step(1.0 / 60.0).odometry_ticks > 0) {
      const OdometrySample& o = w.odometry(0);
      EXPECT_LT((o.q_world_body_est * o.v_body_mps - o.v_world_est_mps).norm(), 1e-12);
      // Ticks inside one step() are not all seen here: start from the first one observed.
      integrated = last >= 0.0 ? Vec3(integrated + o.v_world_est_mps * (o.stamp_s - last)) : o.p_odom_m;
      last = o.stamp_s;
      EXPECT_LT((o.p_odom_m - integrated).norm(), 1e-9);
    }
  }
  EXPECT_GT(w.odometry(0).p_odom_m.x(), 0.3);
}

TEST(World, MocapWithoutNoiseIsTheTruth) {
  World w(head_on_scenario(5));
  w.set_command(0, 0.0, Vec3(0.5, 0.2, 0.0));
  w.step(0.3);
  ASSERT_GT(w.mocap().seq, 0u);
  // The mocap frame was taken at its tick, which here is the current step.
  EXPECT_NEAR(w.mocap().stamp_s, w.time(), 1e-12);
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_EQ(w.mocap().bodies[i].p_world_m, w.truth()[i].p_world_m);
    EXPECT_EQ(w.mocap().bodies[i].v_world_mps, w.truth()[i].v_world_mps);
  }
}

Scenario two_quiet_drones(double gap_m) {
  Scenario s = head_on_scenario(1);
  s.gusts.sigma_mps = 0.0;
  s.odometry.velocity_bias_sigma_mps = 0.0;
  s.odometry.velocity_scale_sigma = 0.0;
  s.odometry.yaw_bias_sigma_rad = 0.0;
  s.odometry.magnetic_heading_error_rad = 0.0;
  s.drones[0].start_position_m = Vec3(-0.5 * gap_m, 0.0, 2.0);
  s.drones[1].start_position_m = Vec3(0.5 * gap_m, 0.0, 2.0);
  return s;
}

TEST(World, HeadOnWithoutAvoidanceCollidesWithTimeAndDepth) {
  World w(two_quiet_drones(4.0));
  for (int k = 0; k < 600; ++k) {
    w.set_command(0, w.time(), Vec3(1.0, 0.0, 0.0));
    w.set_command(1, w.time(), Vec3(-1.0, 0.0, 0.0));
    w.step(0.01);
  }
  ASSERT_EQ(w.collisions().size(), 1u);
  const CollisionEvent& e = w.collisions()[0];
  EXPECT_EQ(e.a, 0u);
  EXPECT_EQ(e.b, 1u);
  // Contact begins when the centre distance falls below 2 * 0.3 m and they pass straight
  // through each other (no contact forces): the deepest point is full overlap, 0.6 m.
  EXPECT_GT(e.start_s, 1.0);
  EXPECT_GT(e.end_s, e.start_s);
  EXPECT_NEAR(e.max_depth_m, 0.6, 0.02);
  EXPECT_GE(e.max_depth_time_s, e.start_s);
  EXPECT_LE(e.max_depth_time_s, e.end_s);
}

TEST(World, CommandStampedBeyondTheTimeoutInTheFuture_CountedDroppedAndTheDroneHovers) {
  // command_timeout_s = 0.5 s (default). A command 10 s ahead of the world clock would never
  // go stale if only past ages were tested; it must be refused like a stale one.
  Scenario s = two_quiet_drones(4.0);
  ASSERT_DOUBLE_EQ(s.dynamics.command_timeout_s, 0.5);
  World w(s);
  w.step(0.2);
  EXPECT_EQ(w.set_command(0, w.time() + 10.0, Vec3(1.0, 0.0, 0.0)), CommandOutcome::rejected_future_stamp);
  EXPECT_EQ(w.set_command(1, w.time() + 0.5 + 1e-6, Vec3(-1.0, 0.0, 0.0)), CommandOutcome::rejected_future_stamp);
  EXPECT_EQ(w.rejected_commands(), 2u);
  for (int k = 0; k < 100; ++k) w.step(0.01);  // 1 s
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(w.truth()[i].hovering) << i;
    EXPECT_LT(w.truth()[i].v_world_mps.norm(), 1e-6) << i;  // noise-free: exactly still
  }
}

TEST(World, CommandStampedInTheFutureWithinTheTimeout_AppliedUntilItsAbsoluteAgeExceedsIt) {
  // Stamped 0.3 s ahead: accepted; it holds while |t - stamp| <= 0.5 s, i.e. for 0.8 s of
  // world time after it was given, then the drone hovers.
  World w(two_quiet_drones(4.0));
  const double stamp = w.time() + 0.3;
  EXPECT_EQ(w.set_command(0, stamp, Vec3(1.0, 0.0, 0.0)), CommandOutcome::accepted);
  EXPECT_EQ(w.rejected_commands(), 0u);
  w.step(0.5);
  EXPECT_FALSE(w.truth()[0].hovering);
  EXPECT_GT(w.truth()[0].v_world_mps.x(), 0.1);
  w.step(0.25);  // t = 0.75: age 0.45 s
  EXPECT_FALSE(w.truth()[0].hovering);
  w.step(0.1);   // t = 0.85: age 0.55 s
  EXPECT_TRUE(w.truth()[0].hovering);
}

TEST(World, ContactUsesTheEllipsoidNotASphere) {
  // Stacked vertically: closer than 0.3 m (two 0.15 m half-heights) overlaps, 0.35 m does not,
  // although both are well inside the 0.6 m horizontal reach of the pair.
  for (double dz : {0.25, 0.35}) {
    Scenario s = two_quiet_drones(4.0);
    s.drones[0].start_position_m = Vec3(0, 0, 2.0);
    s.drones[1].start_position_m = Vec3(0, 0, 2.0 + dz);
    World w(s);
    w.step(0.1);
    EXPECT_EQ(w.collisions().size(), dz < 0.3 ? 1u : 0u) << dz;
    if (!w.collisions().empty()) {
      EXPECT_NEAR(w.collisions()[0].max_depth_m, 0.30 - dz, 1e-6);
    }
  }
}

TEST(World, DronesApartDoNotCollide) {
  World w(two_quiet_drones(4.0));
  w.step(5.0);
  EXPECT_TRUE(w.collisions().empty());
}

TEST(World, EachCameraSeesTheOtherDroneButNotItself) {
  World w(head_on_scenario(9));
  w.step(0.1);
  cv::Mat img;
  w.render_camera(0, img);
  Scenario alone = head_on_scenario(9);
  alone.drones.pop_back();
  World w1(alone);
  w1.step(0.1);
  cv::Mat empty;
  w1.render_camera(0, empty);
  ASSERT_EQ(img.size(), empty.size());
  EXPECT_GT(cv::norm(img, empty, cv::NORM_INF), 50.0);  // drone2's tag is in view
  const CameraIntrinsics& k = w.camera_intrinsics();
  EXPECT_EQ(k.width_px, 640);
  EXPECT_EQ(k.height_px, 360);
}

TEST(World, MagneticHeadingErrorIsBoundedByItsAmplitudeAndDependsOnPosition) {
  Scenario s = head_on_scenario(3);
  s.odometry.magnetic_heading_error_rad = 0.05;
  s.odometry.magnetic_wavelength_m = 4.0;
  const World w(s);
  double lo = 1.0, hi = -1.0;
  for (int k = 0; k <= 400; ++k) {
    const double e = w.magnetic_heading_error(Vec3(-4.0 + 0.02 * k, 0.3, 2.0));
    EXPECT_LE(std::abs(e), 0.05 * std::sqrt(2.0) + 1e-12);
    lo = std::min(lo, e);
    hi = std::max(hi, e);
  }
  // Along 8 m (two periods) the x term sweeps its full range: peak to peak 2A/sqrt(2).
  EXPECT_NEAR(hi - lo, 2.0 * 0.05 / std::sqrt(2.0), 1e-3);
  s.odometry.magnetic_heading_error_rad = 0.0;
  EXPECT_EQ(World(s).magnetic_heading_error(Vec3(1.0, 2.0, 2.0)), 0.0);
}

TEST(World, MagneticHeadingErrorRotatesTheOdometryYawOfAHoveringDrone) {
  Scenario s = two_quiet_drones(4.0);
  s.odometry.attitude_noise_rad = 0.0;
  s.odometry.magnetic_heading_error_rad = 0.05;
  World w(s);
  w.step(0.1);
  for (std::size_t i = 0; i < 2; ++i) {
    const Vec3 x_est = w.odometry(i).q_world_body_est * Vec3::UnitX();
    const Vec3 x_true = w.truth()[i].q_world_body * Vec3::UnitX();
    const double err = std::atan2(x_true.x() * x_est.y() - x_true.y() * x_est.x(), x_true.dot(x_est));
    EXPECT_NEAR(err, w.magnetic_heading_error(w.truth()[i].p_world_m), 1e-6);
  }
}

TEST(World, BackLitCameraLosesContrastByItsGlare) {
  Scenario s = head_on_scenario(9);
  s.camera.noise_sigma = 0.0;
  World plain(s);
  s.camera.backlit_probability = 1.0;
  s.camera.backlit_glare_min = 0.9;
  s.camera.backlit_glare_max = 0.9;
  World lit(s);
  EXPECT_EQ(plain.camera_glare(0), 0.0);
  EXPECT_DOUBLE_EQ(lit.camera_glare(0), 0.9);
  plain.step(0.1);
  lit.step(0.1);
  cv::Mat a, b;
  plain.render_camera(0, a);
  lit.render_camera(0, b);
  double a_lo, a_hi, b_lo, b_hi;
  cv::minMaxLoc(a, &a_lo, &a_hi);
  cv::minMaxLoc(b, &b_lo, &b_hi);
  ASSERT_GT(a_hi - a_lo, 100.0);  // the tag's black and white are in view
  // grey -> 0.1 grey + 229.5: the range shrinks tenfold (within rounding).
  EXPECT_NEAR(b_hi - b_lo, 0.1 * (a_hi - a_lo), 1.5);
  EXPECT_GE(b_lo, 229.0);
}

}  // namespace
}  // namespace orcamesh::world
