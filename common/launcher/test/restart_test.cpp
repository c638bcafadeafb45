#include "orcamesh/launcher/restart.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace orcamesh::launcher {
namespace {

const ExitStatus kOk{false, 0};
const ExitStatus kFail{false, 3};
const ExitStatus kKilled{true, 9};

BackoffParams params() {
  BackoffParams p;
  p.initial_delay_s = 0.1;
  p.factor = 2.0;
  p.max_delay_s = 1.0;
  p.reset_after_s = 10.0;
  return p;
}

TEST(RestartTracker, NoPolicyNeverRestarts) {
  RestartTracker t(parse_restart("no"), params());
  EXPECT_FALSE(t.on_exit(kFail, 1.0, false));
  EXPECT_FALSE(t.on_exit(kKilled, 1.0, false));
  EXPECT_EQ(t.restarts(), 0);
}

TEST(RestartTracker, OnFailureRestartsAfterNonZeroExitOrSignalOnly) {
  RestartTracker t(parse_restart("on-failure"), params());
  EXPECT_FALSE(t.on_exit(kOk, 1.0, false));
  EXPECT_TRUE(t.on_exit(kFail, 1.0, false));
  EXPECT_TRUE(t.on_exit(kKilled, 1.0, false));
  EXPECT_EQ(t.restarts(), 2);
}

TEST(RestartTracker, OnFailureWithMaxRetriesStopsAfterN) {
  RestartTracker t(parse_restart("on-failure:2"), params());
  EXPECT_TRUE(t.on_exit(kFail, 1.0, false));
  EXPECT_TRUE(t.on_exit(kFail, 1.0, false));
  EXPECT_FALSE(t.on_exit(kFail, 1.0, false));
  EXPECT_EQ(t.restarts(), 2);
}

TEST(RestartTracker, AlwaysAndUnlessStoppedRestartAfterCleanExitToo) {
  RestartTracker a(parse_restart("always"), params());
  RestartTracker u(parse_restart("unless-stopped"), params());
  EXPECT_TRUE(a.on_exit(kOk, 1.0, false));
  EXPECT_TRUE(u.on_exit(kOk, 1.0, false));
}

TEST(RestartTracker, NothingRestartsWhileTheLauncherStops) {
  RestartTracker t(parse_restart("always"), params());
  EXPECT_FALSE(t.on_exit(kKilled, 1.0, true));
}

TEST(RestartTracker, BackoffDoublesUpToTheCap) {
  RestartTracker t(parse_restart("always"), params());
  const double expected[] = {0.1, 0.2, 0.4, 0.8, 1.0, 1.0};
  for (double e : expected) {
    const auto d = t.on_exit(kFail, 0.5, false);
    ASSERT_TRUE(d);
    EXPECT_NEAR(*d, e, 1e-12);
  }
}

TEST(RestartTracker, LongRunResetsTheBackoff) {
  RestartTracker t(parse_restart("always"), params());
  (void)t.on_exit(kFail, 0.5, false);
  (void)t.on_exit(kFail, 0.5, false);
  EXPECT_NEAR(*t.on_exit(kFail, 0.5, false), 0.4, 1e-12);
  EXPECT_NEAR(*t.on_exit(kFail, 10.0, false), 0.1, 1e-12);
  EXPECT_NEAR(*t.on_exit(kFail, 0.5, false), 0.2, 1e-12);
}

TEST(BackoffParams, OutOfRangeFieldsAreNamed) {
  BackoffParams p = params();
  p.factor = 0.5;
  try {
    p.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("factor"), std::string::npos);
  }
  p = params();
  p.max_delay_s = 0.01;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = params();
  p.initial_delay_s = 0.0;
  EXPECT_THROW(RestartTracker(parse_restart("always"), p), std::invalid_argument);
}

TEST(ExitStatus, DescribesCodesAndSignals) {
  EXPECT_EQ(kFail.describe(), "exit code 3");
  EXPECT_EQ(kKilled.describe().rfind("signal 9", 0), 0u);
  EXPECT_FALSE(kOk.failed());
  EXPECT_TRUE(kKilled.failed());
}

}  // namespace
}  // namespace orcamesh::launcher
