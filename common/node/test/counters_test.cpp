// The counters line: what is printed reads back to the same fields; what is not a counters
// line is refused whole.
#include "orcamesh/node/counters.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

namespace orcamesh::node {
namespace {

TEST(CountersLine, EveryNodesCountersRoundTripThroughTheLine) {
  AvoidanceNodeCounters a;
  a.decisions_on_states = 1234567890123ull;
  a.decisions_alone = 3;
  a.core.hovers = 17;
  CountersLine line{"avoidance", "drone1", {}};
  add_fields(line, a);
  line.add("median_detect_ms", 1.8125);
  const std::string text = format_counters_line(line);
  EXPECT_EQ(text.rfind("counters avoidance drone1: odometry_in=0 ", 0), 0u) << text;
  const auto back = parse_counters_line(text);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->service, "avoidance");
  EXPECT_EQ(back->drone, "drone1");
  EXPECT_EQ(back->fields, line.fields);
  EXPECT_EQ(back->get("decisions_on_states"), 1234567890123.0);
  EXPECT_EQ(back->get("hovers"), 17.0);
  EXPECT_EQ(back->get("median_detect_ms"), 1.8125);
  EXPECT_FALSE(back->get("no_such_key"));

  CountersLine e{"estimator", "drone2", {}};
  EstimatorNodeCounters ec;
  ec.published_on_frames = 450;
  ec.core.frames_applied = 451;
  add_fields(e, ec);
  const auto eb = parse_counters_line(format_counters_line(e));
  ASSERT_TRUE(eb);
  EXPECT_EQ(eb->get("published_on_frames"), 450.0);
  EXPECT_EQ(eb->get("frames_applied"), 451.0);

  CountersLine d{"detector", "drone3", {}};
  DetectorNodeCounters dc;
  dc.images_in = 481;
  add_fields(d, dc);
  EXPECT_EQ(parse_counters_line(format_counters_line(d))->get("images_in"), 481.0);
}

TEST(CountersLine, MalformedLinesAndNamesAreRefused) {
  EXPECT_FALSE(parse_counters_line("estimator drone1: published=3"));
  EXPECT_FALSE(parse_counters_line("counters estimator drone1 published=3"));
  EXPECT_FALSE(parse_counters_line("counters estimator drone1: published=three"));
  EXPECT_FALSE(parse_counters_line("counters estimator drone1: published=nan"));
  EXPECT_FALSE(parse_counters_line("counters estimator drone1: Published=3"));
  EXPECT_FALSE(parse_counters_line("counters estimator drone1: published=3  x=1"));
  EXPECT_FALSE(parse_counters_line("counters Estimator drone1: a=1"));
  EXPECT_TRUE(parse_counters_line("counters estimator drone1:"));
  CountersLine bad{"estimator", "drone 1", {}};
  EXPECT_THROW(format_counters_line(bad), std::invalid_argument);
  EXPECT_THROW(bad.add("a b", 1.0), std::invalid_argument);
  EXPECT_THROW(bad.add("a", 1.0 / 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace orcamesh::node
