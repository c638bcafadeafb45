#include "orcamesh/observe/meter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace orcamesh::observe {
namespace {

TEST(LogHistogram, QuantilesAreWithinOneBinOfTheTruth) {
  LogHistogram h;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(1e-3, 2e-3);  // 1..2 ms: median 1.5 ms, p99 1.99 ms
  for (int i = 0; i < 100000; ++i) h.add(u(rng));
  const double bin = std::pow(10.0, 1.0 / LogHistogram::kBinsPerDecade);  // 6 % wide
  EXPECT_NEAR(*h.quantile(0.5) / 1.5e-3, 1.0, bin - 1.0);
  EXPECT_NEAR(*h.quantile(0.99) / 1.99e-3, 1.0, bin - 1.0);
  EXPECT_LE(*h.max(), 2e-3);
  EXPECT_EQ(h.count(), 100000u);
}

TEST(LogHistogram, InvalidValuesAreCountedNotBinned) {
  LogHistogram h;
  h.add(-1.0);
  h.add(std::nan(""));
  h.add(INFINITY);
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.invalid(), 3u);
  EXPECT_FALSE(h.quantile(0.5));
}

TEST(TopicMeter, ThirtyHertzStreamGivesThirtyHertzAndOnePeriodGap) {
  TopicMeter m;
  for (int i = 0; i < 301; ++i) {
    const double t = 100.0 + i / 30.0;
    m.add(t + 0.002, t + 0.0005, t);  // 1.5 ms transport, 2 ms age
  }
  const MeterSnapshot s = m.snapshot(110.0);
  EXPECT_EQ(s.samples, 301u);
  ASSERT_TRUE(s.mean_rate_hz);
  EXPECT_NEAR(*s.mean_rate_hz, 30.0, 1e-9);
  EXPECT_NEAR(*s.max_gap_s, 1.0 / 30.0, 1e-9);
  // The 2 s window before t = 110.0 holds samples at 108.0+ (excl.) .. 110.0: 60 of them.
  EXPECT_NEAR(s.window_rate_hz, 30.0, 0.5 + 1e-9);
  EXPECT_NEAR(*s.latency_median_s / 1.5e-3, 1.0, 0.06);
  EXPECT_NEAR(*s.age_median_s / 2e-3, 1.0, 0.06);
  EXPECT_EQ(s.bad_stamps, 0u);
}

TEST(TopicMeter, StalledStreamShowsItsGapAndAnEmptyWindow) {
  TopicMeter m;
  m.add(1.0, 1.0, NAN);
  m.add(1.1, 1.1, NAN);
  m.add(4.1, 4.1, NAN);
  const MeterSnapshot s = m.snapshot(10.0);
  EXPECT_NEAR(*s.max_gap_s, 3.0, 1e-12);
  EXPECT_EQ(s.window_rate_hz, 0.0);
  EXPECT_FALSE(s.age_median_s);  // no header stamps given
}

TEST(TopicMeter, FewerThanTwoSamplesHaveNoRate) {
  TopicMeter m;
  EXPECT_FALSE(m.snapshot(0.0).mean_rate_hz);
  m.add(1.0, 1.0, 1.0);
  EXPECT_FALSE(m.snapshot(1.0).mean_rate_hz);
  m.reset();
  EXPECT_EQ(m.snapshot(1.0).samples, 0u);
}

TEST(TopicMeter, SourceStampsFromTheFutureAreBadStamps) {
  TopicMeter m;
  m.add(1.0, 2.0, 1.5);
  EXPECT_EQ(m.snapshot(1.0).bad_stamps, 2u);
}

TEST(MeterParams, OutOfRangeIsRejected) {
  MeterParams p;
  p.window_s = 0.0;
  EXPECT_THROW(TopicMeter{p}, std::invalid_argument);
  p = MeterParams{};
  p.window_capacity = 3;
  EXPECT_THROW(TopicMeter{p}, std::invalid_argument);
}

TEST(RateExpectation, ParsesAndMatchesRelativeOrFullNames) {
  const RateExpectation e = parse_rate_expectation("camera/image=30");
  EXPECT_EQ(e.pattern, "camera/image");
  EXPECT_DOUBLE_EQ(e.rate_hz, 30.0);
  EXPECT_TRUE(matches(e, "rt/drone1/camera/image"));
  EXPECT_TRUE(matches(e, "rt/drone4/camera/image"));
  EXPECT_FALSE(matches(e, "rt/drone1/camera/image_raw"));
  EXPECT_TRUE(matches(parse_rate_expectation("rt/world/mocap=100"), "rt/world/mocap"));
  EXPECT_FALSE(matches(parse_rate_expectation("rt/world/mocap=100"), "rt/drone1/mocap"));
  EXPECT_THROW((void)parse_rate_expectation("odometry"), std::invalid_argument);
  EXPECT_THROW((void)parse_rate_expectation("odometry=fast"), std::invalid_argument);
  EXPECT_THROW((void)parse_rate_expectation("odometry=-1"), std::invalid_argument);
}

MeterSnapshot at_rate(double hz) {
  MeterSnapshot s;
  s.samples = 100;
  s.first_s = 1000.0;
  s.last_s = 1000.0 + 99.0 / hz;
  s.mean_rate_hz = hz;
  return s;
}

TEST(CheckRates, WithinToleranceOnEveryMatchingTopic) {
  const std::vector<std::pair<std::string, MeterSnapshot>> topics = {
      {"rt/drone1/odometry", at_rate(59.0)}, {"rt/drone2/odometry", at_rate(52.0)}, {"rt/world/mocap", at_rate(100.0)}};
  const auto v = check_rates(topics, {parse_rate_expectation("odometry=60")}, 0.1);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_TRUE(v[0].ok);   // 59 within 6 of 60
  EXPECT_FALSE(v[1].ok);  // 52 is 13 % low
}

TEST(CheckRates, AbsentExpectedTopicFails) {
  const auto v = check_rates({}, {parse_rate_expectation("camera/image=30")}, 0.1);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_FALSE(v[0].ok);
  EXPECT_EQ(v[0].topic, "");
}

TEST(CheckRates, TopicWithTooFewSamplesFails) {
  MeterSnapshot one;
  one.samples = 1;
  const auto v = check_rates({{"rt/drone1/odometry", one}}, {parse_rate_expectation("odometry=60")}, 0.1);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_FALSE(v[0].ok);
}

// A 30 Hz stream over 8 s whose source stops for [gap_from, gap_from + gap_s) and then goes on
// where it was (as the sim does after a slip): what the monitor's meter records.
MeterSnapshot thirty_hz_with_gap(double gap_from_s, double gap_s) {
  TopicMeter m;
  double t = 1000.0;
  while (t < 1008.0) {
    if (t >= 1000.0 + gap_from_s && t < 1000.0 + gap_from_s + gap_s) t += gap_s;
    m.add(t, t, t);
    t += 1.0 / 30.0;
  }
  return m.snapshot(1008.0);
}

// The one verdict for a drone1 camera stream expected at 30 Hz +-10 %.
RateVerdict judge_camera(const MeterSnapshot& s, const std::vector<Stall>& stalls) {
  const auto v = check_rates({{"rt/drone1/camera/image", s}}, {parse_rate_expectation("camera/image=30")}, 0.1, stalls);
  EXPECT_EQ(v.size(), 1u);
  return v.at(0);
}

TEST(CheckRates, GivenAMachineStallWhenTheStreamStopsInItThenTheRateOutsideTheStallIsJudged) {
  // GIVEN the 1.4 s stop of every stream that a CI machine's stall caused (mean 25 Hz)
  const MeterSnapshot s = thirty_hz_with_gap(3.0, 1.4);
  ASSERT_LT(*s.mean_rate_hz, 27.0);
  const std::vector<std::pair<std::string, MeterSnapshot>> topics = {{"rt/drone1/camera/image", s}};
  // WHEN no stall is known THEN the mean rate fails
  const auto plain = check_rates(topics, {parse_rate_expectation("camera/image=30")}, 0.1);
  ASSERT_EQ(plain.size(), 1u);
  EXPECT_FALSE(plain[0].ok);
  EXPECT_EQ(plain[0].stalled_s, 0.0);
  // WHEN the probe saw the machine stop for that time THEN the rate outside it is 30 Hz
  const auto judged = check_rates(topics, {parse_rate_expectation("camera/image=30")}, 0.1, {{1003.0, 1004.4}});
  ASSERT_EQ(judged.size(), 1u);
  EXPECT_TRUE(judged[0].ok) << judged[0].why;
  EXPECT_NEAR(judged[0].stalled_s, 1.4, 1e-9);
  EXPECT_NEAR(*judged[0].outside_stalls_hz, 30.0, 0.5);
  EXPECT_NEAR(*judged[0].measured_hz, *s.mean_rate_hz, 1e-12);  // still reported as measured
}

TEST(CheckRates, AStallAtAnotherTimeDoesNotExcuseAGap) {
  const MeterSnapshot s = thirty_hz_with_gap(3.0, 1.4);
  // The stall is real but outside the stream's span: the gap stays unexplained.
  const RateVerdict v = judge_camera(s, {{990.0, 991.4}});
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.stalled_s, 0.0);
  EXPECT_EQ(v.why, "too slow");
}

TEST(CheckRates, GivenStallsTheSourceMadeUpWhenTheMeanIsNominalThenItPasses) {
  // GIVEN a 30 Hz stream that kept its rate (each short stall followed by a burst) and 1.2 s
  // of short stalls in its 8 s: outside the stalls it looks 17 % fast
  MeterSnapshot s = at_rate(30.0);
  s.samples = 241;
  s.last_s = s.first_s + 8.0;
  s.mean_rate_hz = 30.0;
  std::vector<Stall> stalls;
  for (int k = 0; k < 12; ++k) stalls.push_back({s.first_s + 0.5 + 0.6 * k, s.first_s + 0.6 + 0.6 * k});
  const auto v = check_rates({{"rt/world/mocap", s}}, {parse_rate_expectation("rt/world/mocap=30")}, 0.1, stalls);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_GT(*v[0].outside_stalls_hz, 33.0);
  EXPECT_TRUE(v[0].ok) << v[0].why;  // the mean is nominal
}

TEST(CheckRates, GivenStallsAStreamTooFastCountingThemOrTooSlowOutsideThemFails) {
  std::vector<Stall> stalls = {{1001.0, 1001.5}};
  MeterSnapshot fast = at_rate(40.0);
  MeterSnapshot slow = at_rate(20.0);
  const auto v = check_rates({{"rt/drone1/odometry", fast}, {"rt/drone2/odometry", slow}},
                             {parse_rate_expectation("odometry=30")}, 0.1, stalls);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_FALSE(v[0].ok);
  EXPECT_EQ(v[0].why, "too fast");
  EXPECT_FALSE(v[1].ok);
  EXPECT_EQ(v[1].why, "too slow, also outside the machine stalls");
}

TEST(CheckRates, AMachineStalledForMoreThanAQuarterOfTheSpanFailsTheCheck) {
  const MeterSnapshot s = thirty_hz_with_gap(2.0, 2.5);
  const RateVerdict v = judge_camera(s, {{1002.0, 1004.5}});
  EXPECT_FALSE(v.ok);
  EXPECT_FALSE(v.outside_stalls_hz);
  EXPECT_NEAR(v.stalled_s, 2.5, 1e-9);
}

}  // namespace
}  // namespace orcamesh::observe
