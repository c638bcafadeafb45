// The timing contract: its run-time form refuses every order the compile-time checks refuse,
// and stamp checks place hostile stamps where they belong.
#include "orcamesh/node/timing.hpp"

#include <climits>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace orcamesh::node::timing {
namespace {

void expect_refused(const NodeTiming& t, const std::string& field) {
  try {
    t.validate();
    FAIL() << "accepted a timing that breaks the contract at " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(Timing, DefaultsKeepTheContractOrder) {
  EXPECT_NO_THROW(NodeTiming{}.validate());
  EXPECT_LT(kFramesMissingAfter_s, kDecideAloneAfter_s);
  EXPECT_NEAR(kFramesMissingAfter_s, 0.1, 1e-12);  // three periods of the paper's 30 Hz camera
}

TEST(Timing, EachBrokenOrderIsRefusedNamingTheField) {
  NodeTiming t;
  t.frames_missing_after_s = 0.16;
  expect_refused(t, "frames_missing_after_s");
  t = {};
  t.decide_alone_after_s = 0.25;
  expect_refused(t, "decide_alone_after_s");
  t = {};
  t.control_deadline_s = 0.35;
  expect_refused(t, "control_deadline_s");
  t = {};
  t.relative_stale_hover_s = 0.6;
  expect_refused(t, "relative_stale_hover_s");
  t = {};
  t.max_stamp_ahead_s = std::numeric_limits<double>::quiet_NaN();
  expect_refused(t, "max_stamp_ahead_s");
  t = {};
  t.max_stamp_age_s = -1.0;
  expect_refused(t, "max_stamp_age_s");
}

TEST(Timing, StampChecksPlaceHostileStampsOutside) {
  const double now = 1.7e9;
  EXPECT_EQ(check_stamp(now - 0.002, now, kMaxStampAhead_s, kMaxStampAge_s), StampCheck::kOk);
  EXPECT_EQ(check_stamp(now + 0.4, now, kMaxStampAhead_s, kMaxStampAge_s), StampCheck::kOk);
  EXPECT_EQ(check_stamp(now + 60.0, now, kMaxStampAhead_s, kMaxStampAge_s), StampCheck::kAhead);
  // builtin_interfaces/Time {INT32_MAX, 999999999}
  EXPECT_EQ(check_stamp(double(INT32_MAX) + 0.999999999, now, kMaxStampAhead_s, kMaxStampAge_s), StampCheck::kAhead);
  EXPECT_EQ(check_stamp(now - 1.5, now, kMaxStampAhead_s, kMaxStampAge_s), StampCheck::kTooOld);
  EXPECT_EQ(check_stamp(0.0, now, kMaxStampAhead_s, kMaxStampAge_s), StampCheck::kTooOld);
  EXPECT_EQ(check_stamp(std::nan(""), now, kMaxStampAhead_s, kMaxStampAge_s), StampCheck::kNotFinite);
  EXPECT_EQ(check_stamp(-std::numeric_limits<double>::infinity(), now, kMaxStampAhead_s, kMaxStampAge_s),
            StampCheck::kNotFinite);
}

TEST(Timing, TheNodeClockNeverStepsBackAndAdmittedStampsAreCountedOnce) {
  NodeClock c;
  EXPECT_FALSE(c.first_s());
  EXPECT_EQ(c.advance(10.0), 10.0);
  EXPECT_EQ(c.advance(9.0), 10.0);  // a clock stepped back is held
  EXPECT_EQ(c.advance(10.5), 10.5);
  EXPECT_EQ(c.first_s(), 10.0);
  std::uint64_t ahead = 0, old = 0;
  const NodeTiming t;
  EXPECT_TRUE(admit_stamp(10.4, 10.5, t, ahead, old));
  EXPECT_FALSE(admit_stamp(70.5, 10.5, t, ahead, old));
  EXPECT_FALSE(admit_stamp(std::nan(""), 10.5, t, ahead, old));
  EXPECT_FALSE(admit_stamp(1.0, 10.5, t, ahead, old));
  EXPECT_EQ(ahead, 1u);
  EXPECT_EQ(old, 2u);
}

}  // namespace
}  // namespace orcamesh::node::timing
