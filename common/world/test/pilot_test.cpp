// Pilots: the scripted human operators (delay, jitter, start), the stick mapping of a gamepad.
#include <gtest/gtest.h>

#include <cmath>

#include "orcamesh/world/pilot.hpp"

namespace orcamesh::world {
namespace {

std::vector<MocapFrame::Body> two_bodies(const Vec3& a, const Vec3& b) {
  std::vector<MocapFrame::Body> v(2);
  v[0].p_world_m = a;
  v[1].p_world_m = b;
  return v;
}

PilotSpec calm(PilotSpec::Type type) {
  PilotSpec p;
  p.type = type;
  p.jitter_sigma_mps = 0.0;
  p.reaction_time_s = 0.0;
  p.start_time_s = 0.0;
  return p;
}

TEST(Pilot, StraightPilotFliesItsDirectionAtItsSpeedAndHoldsAltitude) {
  PilotSpec spec = calm(PilotSpec::Type::straight);
  spec.direction = Vec3(0.0, 2.0, 0.0);
  spec.speed_mps = 0.8;
  spec.altitude_m = 2.0;
  StraightPilot p(spec, 0, 1);
  const auto bodies = two_bodies(Vec3(0, 0, 1.9), Vec3(5, 0, 2));
  const Vec3 v = p.preferred_velocity({1.0, &bodies});
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), 0.8, 1e-12);
  EXPECT_NEAR(v.z(), 0.5 * 0.1, 1e-12);  // gain 0.5/s times 0.1 m low
}

TEST(Pilot, NothingBeforeTheStartTime) {
  PilotSpec spec = calm(PilotSpec::Type::straight);
  spec.start_time_s = 2.0;
  StraightPilot p(spec, 0, 1);
  const auto bodies = two_bodies(Vec3(0, 0, 2), Vec3(5, 0, 2));
  EXPECT_EQ(p.preferred_velocity({1.0, &bodies}), Vec3::Zero());
  EXPECT_GT(p.preferred_velocity({2.0, &bodies}).x(), 0.5);
}

TEST(Pilot, MaliciousPilotSteersAtTheTargetAfterItsReactionTime) {
  PilotSpec spec = calm(PilotSpec::Type::malicious);
  spec.speed_mps = 1.0;
  spec.reaction_time_s = 0.3;
  MaliciousPilot p(spec, 0, 1, 1);
  const auto ahead = two_bodies(Vec3(0, 0, 2), Vec3(3, 0, 2));
  const auto left = two_bodies(Vec3(0, 0, 2), Vec3(0, 3, 2));
  // Reaction: nothing for the first 0.3 s, then the intent seen 0.3 s earlier.
  EXPECT_EQ(p.preferred_velocity({0.0, &ahead}), Vec3::Zero());
  Vec3 v = p.preferred_velocity({0.3, &ahead});
  EXPECT_NEAR(v.x(), 1.0, 1e-12);
  // The target jumps to the left at t = 0.4: still steering ahead until 0.7.
  v = p.preferred_velocity({0.4, &left});
  EXPECT_NEAR(v.x(), 1.0, 1e-12);
  v = p.preferred_velocity({0.6, &left});
  EXPECT_NEAR(v.x(), 1.0, 1e-12);
  v = p.preferred_velocity({0.7, &left});
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), 1.0, 1e-12);
}

TEST(Pilot, JitterHasItsSpreadAndIsSeeded) {
  PilotSpec spec = calm(PilotSpec::Type::straight);
  spec.jitter_sigma_mps = 0.1;
  spec.jitter_time_s = 0.5;
  spec.speed_mps = 0.0;
  StraightPilot a(spec, 0, 99), b(spec, 0, 99), c(spec, 0, 100);
  const auto bodies = two_bodies(Vec3(0, 0, 2), Vec3(5, 0, 2));
  double sum_sq = 0.0;
  int n = 0;
  bool differs = false;
  for (int k = 0; k < 20000; ++k) {
    const double t = k * 0.05;
    const Vec3 va = a.preferred_velocity({t, &bodies});
    EXPECT_EQ(va, b.preferred_velocity({t, &bodies}));
    differs = differs || va != c.preferred_velocity({t, &bodies});
    sum_sq += va.x() * va.x();
    ++n;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.1, 0.015);
}

TEST(Pilot, JitterAtATimeIsTheSameHoweverOftenThePilotWasAsked) {
  // One pilot asked every 50 ms, one that missed views (asked at 60 ms, 110 ms, ... and with
  // gaps of up to 0.3 s), one asked at odd times: where two are asked at the same time they
  // say the same, bit for bit.
  PilotSpec spec = calm(PilotSpec::Type::straight);
  spec.jitter_sigma_mps = 0.1;
  spec.speed_mps = 0.5;
  StraightPilot every(spec, 0, 7), missing(spec, 0, 7), odd(spec, 0, 7);
  const auto bodies = two_bodies(Vec3(0, 0, 2), Vec3(5, 0, 2));
  int compared = 0;
  for (int k = 0; k < 400; ++k) {
    const double t = k * 0.05;
    const Vec3 v = every.preferred_velocity({t, &bodies});
    if (k % 7 == 3 || k % 11 == 5) {
      // missed views: this one is asked 10 ms late instead (a later frame)
      missing.preferred_velocity({t + 0.01, &bodies});
    } else {
      EXPECT_EQ(v, missing.preferred_velocity({t, &bodies})) << t;
      ++compared;
    }
    if (k % 13 == 0) {
      EXPECT_EQ(v, odd.preferred_velocity({t, &bodies})) << t;
    }
  }
  EXPECT_GT(compared, 300);
  // A hostile time far ahead draws nothing for ten minutes of grid: it returns at once.
  EXPECT_TRUE(every.preferred_velocity({1e15, &bodies}).allFinite());
}

TEST(Pilot, StationaryPilotNeverMoves) {
  StationaryPilot p;
  const auto bodies = two_bodies(Vec3(0, 0, 2), Vec3(0.5, 0, 2));
  EXPECT_EQ(p.preferred_velocity({10.0, &bodies}), Vec3::Zero());
}

TEST(Pilot, BadViewGivesZero) {
  StraightPilot p(calm(PilotSpec::Type::straight), 3, 1);
  const auto bodies = two_bodies(Vec3(0, 0, 2), Vec3(0.5, 0, 2));
  EXPECT_EQ(p.preferred_velocity({1.0, &bodies}), Vec3::Zero());  // index out of range
  EXPECT_EQ(p.preferred_velocity({1.0, nullptr}), Vec3::Zero());
  StraightPilot q(calm(PilotSpec::Type::straight), 0, 1);
  const auto nan_bodies = two_bodies(Vec3(NAN, 0, 2), Vec3(0.5, 0, 2));
  EXPECT_EQ(q.preferred_velocity({1.0, &nan_bodies}), Vec3::Zero());
}

TEST(Pilot, ScriptedPilotsComeFromTheScenario) {
  Scenario s = head_on_scenario();
  s.drones[1].pilot.type = PilotSpec::Type::malicious;
  s.drones[1].pilot.target = "drone1";
  EXPECT_NE(dynamic_cast<StraightPilot*>(make_scripted_pilot(s, 0).get()), nullptr);
  EXPECT_NE(dynamic_cast<MaliciousPilot*>(make_scripted_pilot(s, 1).get()), nullptr);
  s.drones[1].pilot.type = PilotSpec::Type::gamepad;
  EXPECT_THROW(make_scripted_pilot(s, 1), std::invalid_argument);
}

TEST(GamepadMapping, DeadzoneExpoAndLimits) {
  PilotSpec spec;
  spec.deadzone = 0.1;
  spec.expo = 0.0;
  spec.max_speed_mps = 1.0;
  spec.max_vz_mps = 0.5;
  EXPECT_EQ(velocity_from_sticks({0.05, -0.08, 0.09}, spec), Vec3::Zero());
  Vec3 v = velocity_from_sticks({1.0, 0.0, -1.0}, spec);
  EXPECT_NEAR(v.x(), 1.0, 1e-12);
  EXPECT_NEAR(v.z(), -0.5, 1e-12);
  // Continuous at the dead-zone edge, linear beyond it.
  EXPECT_NEAR(velocity_from_sticks({0.55, 0.0, 0.0}, spec).x(), 0.5, 1e-12);
  // Diagonal full stick is limited to the horizontal max speed.
  v = velocity_from_sticks({1.0, 1.0, 0.0}, spec);
  EXPECT_NEAR(std::hypot(v.x(), v.y()), 1.0, 1e-12);
  // Expo: half way with expo 1 is cubic.
  spec.expo = 1.0;
  EXPECT_NEAR(velocity_from_sticks({0.55, 0.0, 0.0}, spec).x(), 0.125, 1e-12);
  // Out of range and non-finite axes.
  EXPECT_NEAR(velocity_from_sticks({3.0, 0.0, 0.0}, spec).x(), 1.0, 1e-12);
  EXPECT_EQ(velocity_from_sticks({NAN, INFINITY, -NAN}, spec), Vec3::Zero());
}

}  // namespace
}  // namespace orcamesh::world
