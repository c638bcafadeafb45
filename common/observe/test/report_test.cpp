// The monitor's report without DDS: the JSON document from what was observed, and its text
// (the lines the monitor's tests and the flight scripts read).
#include "orcamesh/observe/report.hpp"

#include <sstream>

#include <gtest/gtest.h>

namespace orcamesh::observe {
namespace {

// drone1's detector reads the sim's image; `cross` adds drone2's estimator reading drone1's
// cmd_velocity (a violation).
ReportInputs observed(bool cross) {
  ReportInputs in;
  in.measured_s = 10.0;
  in.observer = "world/monitor";
  auto participant = [&](const std::string& prefix, const std::string& name, const std::string& ns,
                         std::vector<std::string> locators = {}) {
    ParticipantInfo p;
    p.guid_prefix = prefix;
    p.name = name;
    p.drone = ns;
    p.host = "h";
    p.locators = std::move(locators);
    in.graph.participants.push_back(p);
  };
  auto endpoint = [&](const std::string& prefix, bool writer, const std::string& topic, const std::string& type) {
    EndpointInfo e;
    e.guid = prefix + "|" + std::to_string(in.graph.endpoints.size());
    e.participant_guid_prefix = prefix;
    e.is_writer = writer;
    e.topic = topic;
    e.type = type;
    in.graph.endpoints.push_back(e);
  };
  participant("s", "world/sim", "world", {"UDPv4:[127.0.0.1]:7410", "UDPv4:[239.255.0.1]:7400", "SHM:[_]:0"});
  participant("d", "drone1/detector", "drone1");
  participant("m", "world/monitor", "world");
  in.graph.participants.back().local = true;
  endpoint("s", true, "rt/drone1/camera/image", "sensor_msgs::msg::dds_::Image_");
  endpoint("d", false, "rt/drone1/camera/image", "sensor_msgs::msg::dds_::Image_");
  if (cross) {
    participant("e", "drone2/estimator", "drone2");
    participant("a", "drone1/avoidance", "drone1");
    endpoint("a", true, "rt/drone1/cmd_velocity", "geometry_msgs::msg::dds_::TwistStamped_");
    endpoint("e", false, "rt/drone1/cmd_velocity", "geometry_msgs::msg::dds_::TwistStamped_");
  }
  MeterSnapshot s;
  s.samples = 301;
  s.mean_rate_hz = 30.0;
  s.window_rate_hz = 29.5;
  s.latency_median_s = 0.0004;
  in.snapshots.emplace_back("rt/drone1/camera/image", s);
  in.readers["rt/drone1/camera/image"] = {1, 2, "", 1};
  in.health["rt/drone1/camera/image"].reader_deadline_misses = 3;
  return in;
}

TEST(Report, GivenAnObservedMeshThenTheDocumentHasItsParticipantsTopicsAndIsolation) {
  const nlohmann::json j = make_report(observed(false), {});
  EXPECT_EQ(j["observer"], "world/monitor");
  ASSERT_EQ(j["participants"].size(), 2u);  // not the monitor itself
  EXPECT_EQ(j["participants"][0]["addresses"], nlohmann::json::array({"127.0.0.1"}));  // unicast UDPv4 only
  ASSERT_EQ(j["topics"].size(), 1u);
  const auto& t = j["topics"][0];
  EXPECT_EQ(t["topic"], "rt/drone1/camera/image");
  EXPECT_EQ(t["samples"], 301);
  EXPECT_DOUBLE_EQ(t["latency_ms"]["median"].get<double>(), 0.4);
  EXPECT_TRUE(t["latency_ms"]["p99"].is_null());
  EXPECT_EQ(t["writers_alive"], 1);
  EXPECT_EQ(t["writers_lost"], 2);
  EXPECT_EQ(t["reader_deadline_misses"], 3);
  EXPECT_FALSE(t.contains("not_measured"));
  EXPECT_EQ(t["reader_matched"], 1);
  EXPECT_TRUE(j["isolation"]["ok"].get<bool>());
  EXPECT_TRUE(j["rates"]["ok"].get<bool>());
}

// A reader short of its topic's writers: its count in the document, and named under the text
// report's table; a reader that matched every writer is not named.
TEST(Report, GivenAReaderShortOfItsWritersThenTheReportNamesIt) {
  ReportInputs in = observed(false);
  in.readers["rt/drone1/camera/image"] = {0, 0, "", 0};
  nlohmann::json j = make_report(in, {});
  EXPECT_EQ(j["topics"][0]["reader_matched"], 0);
  std::ostringstream text;
  print_report(j, text);
  EXPECT_NE(text.str().find("reader of rt/drone1/camera/image: matches 0 of its 1 writer\n"), std::string::npos) << text.str();

  in.readers["rt/drone1/camera/image"] = {1, 0, "", 1};
  j = make_report(in, {});
  text.str("");
  print_report(j, text);
  EXPECT_EQ(text.str().find("reader of "), std::string::npos) << text.str();
}

// The endpoints' own counters: rates between two mesh stats of a participant, a writer's summed
// into sent_hz; nothing from stats too close together, nor from a counter that went back.
TEST(Report, OwnCountersGiveEachEndpointsRateAndTheWritersSum) {
  CounterSample first, last;
  first.stamp_s = 100.0;
  last.stamp_s = 110.0;
  first.counts[{"rt/drone1/camera/image", true}] = {1000, 0};
  last.counts[{"rt/drone1/camera/image", true}] = {1300, 0};
  first.counts[{"rt/drone1/odometry", true}] = {500, 0};
  last.counts[{"rt/drone1/odometry", true}] = {20, 0};  // restarted: no rate
  CounterSample det_first, det_last;
  det_first.stamp_s = 100.5;
  det_last.stamp_s = 110.5;
  det_first.counts[{"rt/drone1/camera/image", false}] = {990, 4};
  det_last.counts[{"rt/drone1/camera/image", false}] = {1285, 9};
  ReportInputs in = observed(false);
  add_counter_rates("world/sim", first, last, in.counter_rates);
  add_counter_rates("drone1/detector", det_first, det_last, in.counter_rates);
  CounterSample too_close = first;
  too_close.stamp_s = 100.2;
  add_counter_rates("world/other", first, too_close, in.counter_rates);
  EXPECT_EQ(in.counter_rates.count("rt/drone1/odometry"), 0u);
  ASSERT_EQ(in.counter_rates["rt/drone1/camera/image"].size(), 2u);

  const nlohmann::json j = make_report(in, {});
  const auto& t = j["topics"][0];
  ASSERT_TRUE(t.contains("own_counters"));
  EXPECT_DOUBLE_EQ(t["sent_hz"].get<double>(), 30.0);
  bool saw_reader = false;
  for (const auto& e : t["own_counters"]) {
    if (e["writer"].get<bool>()) continue;
    saw_reader = true;
    EXPECT_EQ(e["participant"], "drone1/detector");
    EXPECT_DOUBLE_EQ(e["rate_hz"].get<double>(), 29.5);
    EXPECT_EQ(e["samples_lost"], 5);
  }
  EXPECT_TRUE(saw_reader);
  std::ostringstream text;
  print_report(j, text);
  EXPECT_NE(text.str().find("sent"), std::string::npos);
  EXPECT_NE(text.str().find("30.0"), std::string::npos);
  // Without counters, no sent rate.
  EXPECT_FALSE(make_report(observed(false), {})["topics"][0].contains("sent_hz"));
}

TEST(Report, TheTextNamesEachTopicWithItsShortTypeAndLinksAndSaysIsolationOk) {
  const nlohmann::json j = make_report(observed(false), {});
  std::ostringstream os;
  print_report(j, os);
  print_isolation(j["isolation"], os);
  const std::string text = os.str();
  EXPECT_NE(text.find("participants: 2   (measured 10.0 s)"), std::string::npos) << text;
  EXPECT_NE(text.find("sensor_msgs/Image"), std::string::npos) << text;
  EXPECT_NE(text.find("      world/sim -> drone1/detector"), std::string::npos) << text;
  EXPECT_NE(text.find("1!2"), std::string::npos) << text;  // live writers, lost ones
  EXPECT_NE(text.find("isolation: OK: 1 control-path participants"), std::string::npos) << text;
}

TEST(Report, GivenACrossDroneReaderThenIsolationIsViolatedAndThePairIsNamed) {
  const nlohmann::json j = make_report(observed(true), {});
  EXPECT_FALSE(j["isolation"]["ok"].get<bool>());
  std::ostringstream os;
  print_isolation(j["isolation"], os);
  EXPECT_NE(os.str().find("isolation: VIOLATED (1):"), std::string::npos) << os.str();
  EXPECT_NE(os.str().find("drone2/estimator"), std::string::npos) << os.str();
}

TEST(Report, GivenNoControlParticipantThenNothingToCheckAndNotOk) {
  ReportInputs in;
  const nlohmann::json j = make_report(in, {});
  EXPECT_FALSE(j["isolation"]["ok"].get<bool>());
  EXPECT_TRUE(j["participants"].is_array());
  std::ostringstream os;
  print_isolation(j["isolation"], os);
  EXPECT_NE(os.str().find("isolation: NOTHING TO CHECK"), std::string::npos) << os.str();
}

TEST(Report, RateChecksPassWithinTheToleranceAndFailOutsideItWithAReason) {
  ReportChecks checks;
  checks.expectations = {parse_rate_expectation("camera/image=30"), parse_rate_expectation("odometry=60")};
  checks.tolerance = 0.1;
  const nlohmann::json j = make_report(observed(false), checks);
  EXPECT_FALSE(j["rates"]["ok"].get<bool>());  // no odometry topic
  std::ostringstream os;
  print_rate_checks(j, os);
  EXPECT_NE(os.str().find("rate ok:   rt/drone1/camera/image 30.0 Hz, expected 30.0 Hz +-10 %"), std::string::npos)
      << os.str();
  EXPECT_NE(os.str().find("rate FAIL: odometry - Hz, expected 60.0 Hz +-10 %: "), std::string::npos) << os.str();
}

TEST(Report, ShortTypeDropsTheDdsPartsOfAGeneratedName) {
  EXPECT_EQ(short_type("sensor_msgs::msg::dds_::Image_"), "sensor_msgs/Image");
  EXPECT_EQ(short_type("Plain"), "Plain");
}

}  // namespace
}  // namespace orcamesh::observe
