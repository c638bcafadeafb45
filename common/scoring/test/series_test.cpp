#include "orcamesh/scoring/series.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace orcamesh::scoring {
namespace {

TEST(Trajectory, InterpolatesLinearlyBetweenSamples) {
  Trajectory tr({{0.0, Vec3(0, 0, 2), Vec3(1, 0, 0)}, {1.0, Vec3(1, 2, 2), Vec3(3, 0, 0)}});
  const auto s = tr.at(0.25);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->p_world_m.x(), 0.25, 1e-12);
  EXPECT_NEAR(s->p_world_m.y(), 0.5, 1e-12);
  EXPECT_NEAR(s->p_world_m.z(), 2.0, 1e-12);
  EXPECT_NEAR(s->v_world_mps.x(), 1.5, 1e-12);
  EXPECT_NEAR(tr.at(1.0)->p_world_m.y(), 2.0, 1e-12);
  EXPECT_NEAR(tr.at(0.0)->p_world_m.x(), 0.0, 1e-12);
}

TEST(Trajectory, OutsideMeasuredSpanGivesNoTruth) {
  Trajectory tr({{1.0, Vec3::Zero(), Vec3::Zero()}, {2.0, Vec3::Ones(), Vec3::Zero()}});
  EXPECT_FALSE(tr.at(0.999).has_value());
  EXPECT_FALSE(tr.at(2.001).has_value());
  EXPECT_FALSE(tr.at(std::numeric_limits<double>::quiet_NaN()).has_value());
  EXPECT_FALSE(Trajectory().at(0.0).has_value());
}

TEST(Trajectory, SortsAndRejectsNonFiniteAndDuplicateStamps) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Trajectory tr({{2.0, Vec3(2, 0, 0), Vec3::Zero()},
                 {1.0, Vec3(1, 0, 0), Vec3::Zero()},
                 {1.5, Vec3(nan, 0, 0), Vec3::Zero()},
                 {1.0, Vec3(9, 0, 0), Vec3::Zero()},
                 {nan, Vec3::Zero(), Vec3::Zero()}});
  ASSERT_EQ(tr.samples().size(), 2u);
  EXPECT_EQ(tr.rejected(), 3u);
  EXPECT_DOUBLE_EQ(tr.start_s(), 1.0);
  EXPECT_DOUBLE_EQ(tr.end_s(), 2.0);
  // The first of two equal stamps is kept (stable order), the NaN sample never interpolated.
  EXPECT_NEAR(tr.at(1.5)->p_world_m.x(), 1.5, 1e-12);
}

TEST(Trajectory, EmptyTrajectoryHasNoSpan) {
  EXPECT_THROW((void)Trajectory().start_s(), std::logic_error);
  EXPECT_THROW((void)Trajectory().end_s(), std::logic_error);
}

TEST(TrialRecord, UnknownDroneNameThrowsNamingIt) {
  TrialRecord t;
  t.drones.push_back({});
  t.drones.back().name = "drone1";
  EXPECT_EQ(&t.drone("drone1"), &t.drones[0]);
  try {
    (void)t.drone("drone7");
    FAIL() << "expected std::out_of_range";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("drone7"), std::string::npos);
  }
}

}  // namespace
}  // namespace orcamesh::scoring
