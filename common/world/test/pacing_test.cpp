// The simulator's pacing on a fake clock: on schedule, behind within the bound, a slip.
#include "orcamesh/world/pacing.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

namespace orcamesh::world {
namespace {

TEST(Pacer, GivenTheWorldOnScheduleThenItWaitsForEachStep) {
  Pacer p({1.0, 0.25, 0.01}, 100.0, 0.0);
  const auto n = p.next(100.0, 0.0);
  EXPECT_FALSE(n.step);
  EXPECT_NEAR(n.wake_s, 100.01, 1e-12);
  EXPECT_TRUE(p.next(100.01, 0.0).step);
  EXPECT_FALSE(p.next(100.015, 0.01).step);
}

TEST(Pacer, GivenARateFactorThenTheWorldRunsThatMuchFaster) {
  Pacer p({2.0, 0.25, 0.01}, 0.0, 0.0);
  EXPECT_NEAR(p.next(0.0, 0.0).wake_s, 0.005, 1e-12);
  EXPECT_TRUE(p.next(1.0, 1.99).step);   // 2 s of world due after 1 s
  EXPECT_FALSE(p.next(1.0, 2.0).step);
}

TEST(Pacer, GivenTheWorldBehindWithinTheBoundThenItCatchesUpStepByStep) {
  Pacer p({1.0, 0.25, 0.01}, 0.0, 0.0);
  const auto n = p.next(0.2, 0.0);  // 0.2 s behind: steps, no slip
  EXPECT_TRUE(n.step);
  EXPECT_EQ(n.slipped_s, 0.0);
  EXPECT_EQ(p.slips(), 0u);
  EXPECT_TRUE(p.next(0.2, 0.1).step);
}

TEST(Pacer, GivenAStallBeyondTheBoundThenOneSlipAndTheScheduleRestartsFromNow) {
  Pacer p({1.0, 0.25, 0.01}, 0.0, 0.0);
  ASSERT_TRUE(p.next(1.0, 0.99).step);
  const auto n = p.next(2.5, 1.0);  // the machine stopped 1.5 s
  EXPECT_TRUE(n.step);
  EXPECT_NEAR(n.slipped_s, 1.5, 1e-9);
  EXPECT_EQ(p.slips(), 1u);
  EXPECT_NEAR(p.lost_s(), 1.5, 1e-9);
  EXPECT_FALSE(p.next(2.5, 1.01).step);  // on schedule again: no burst of catch-up steps
  EXPECT_NEAR(p.next(2.5, 1.01).wake_s, 2.52, 1e-9);
}

TEST(Pacer, BadParamsAreRefusedNamingTheField) {
  EXPECT_THROW(Pacer({0.0, 0.25, 0.01}, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(Pacer({1.0, -1.0, 0.01}, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(Pacer({1.0, 0.25, 0.0}, 0.0, 0.0), std::invalid_argument);
}

TEST(SlotRing, EachSensorUsesItsSlotsInTurn) {
  SlotRing r(6, 3);
  EXPECT_EQ(r.take(), 6u);
  EXPECT_EQ(r.take(), 7u);
  EXPECT_EQ(r.take(), 8u);
  EXPECT_EQ(r.take(), 6u);
  EXPECT_EQ(r.end(), 9u);
  EXPECT_THROW(SlotRing(0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace orcamesh::world
