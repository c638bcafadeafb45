// The live view's scene without DDS: what the page gets from truth, estimates, commands and
// decisions, and when its alarms open and close.
#include "orcamesh/observe/live.hpp"

#include <gtest/gtest.h>

namespace orcamesh::observe {
namespace {

using geometry::Vec3;

LiveBody body(const std::string& name, double x, double y = 0.0, double z = 2.0) {
  LiveBody b;
  b.name = name;
  b.p_world_m = Vec3(x, y, z);
  b.v_world_mps = Vec3(name == "drone1" ? 0.5 : -0.5, 0.0, 0.0);
  return b;
}

avoidance::Decision decision(double stamp_s, avoidance::Mode mode) {
  avoidance::Decision d;
  d.stamp_s = stamp_s;
  d.mode = mode;
  d.preferred_velocity_mps = Vec3(0.5, 0.0, 0.0);
  d.cmd_velocity_mps = mode == avoidance::Mode::kAvoiding ? Vec3(0.5, 0.1, 0.0) : Vec3::Zero();
  if (mode == avoidance::Mode::kAvoiding) {
    avoidance::NeighborStatus n;
    n.drone = "drone2";
    n.constraint.u_mps = Vec3(0.0, 0.2, 0.0);
    n.constraint.active = true;
    d.neighbors.push_back(n);
  }
  return d;
}

TEST(LiveScene, GivenTruthOfTwoDronesThenTheSceneListsBothWithPositionsAndFlightTime) {
  LiveScene s(LiveParams{});
  s.on_mocap(100.0, {body("drone2", 3.0), body("drone1", -3.0)});
  s.on_mocap(100.5, {body("drone2", 2.75), body("drone1", -2.75)});
  const auto j = s.snapshot(100.6);
  EXPECT_EQ(j["kind"], "scene");
  EXPECT_DOUBLE_EQ(j["t_s"].get<double>(), 0.5);
  ASSERT_EQ(j["drones"].size(), 2u);
  EXPECT_EQ(j["drones"][0]["name"], "drone1");  // name order
  EXPECT_DOUBLE_EQ(j["drones"][0]["p"][0].get<double>(), -2.75);
  EXPECT_DOUBLE_EQ(j["drones"][1]["v"][0].get<double>(), -0.5);
  EXPECT_NEAR(j["drones"][0]["age_s"].get<double>(), 0.1, 1e-9);
  EXPECT_FALSE(j["drones"][0]["stale"].get<bool>());
  EXPECT_EQ(j["counts"]["mocap_frames"], 2);
}

TEST(LiveScene, GivenAFrameNotNewerThanTheNewestThenItIsIgnoredAndCounted) {
  LiveScene s(LiveParams{});
  s.on_mocap(10.0, {body("drone1", 1.0)});
  s.on_mocap(10.0, {body("drone1", 5.0)});
  s.on_mocap(9.0, {body("drone1", 5.0)});
  EXPECT_EQ(s.ignored(), 2u);
  EXPECT_DOUBLE_EQ(s.snapshot(10.0)["drones"][0]["p"][0].get<double>(), 1.0);
}

TEST(LiveScene, GivenTruthOlderThanTheStaleBoundThenTheDroneIsShownStale) {
  LiveParams p;
  p.stale_after_s = 1.0;
  LiveScene s(p);
  s.on_mocap(10.0, {body("drone1", 1.0)});
  EXPECT_FALSE(s.snapshot(10.9)["drones"][0]["stale"].get<bool>());
  EXPECT_TRUE(s.snapshot(11.1)["drones"][0]["stale"].get<bool>());
}

TEST(LiveScene, GivenADroneKnownOnlyFromItsCommandsThenItIsListedWithoutTruth) {
  LiveScene s(LiveParams{});
  s.on_command("drone3", 5.0, Vec3(0.1, 0.2, 0.3));
  const auto j = s.snapshot(5.25);
  ASSERT_EQ(j["drones"].size(), 1u);
  EXPECT_TRUE(j["drones"][0]["p"].is_null());
  EXPECT_TRUE(j["drones"][0]["stale"].get<bool>());
  EXPECT_DOUBLE_EQ(j["drones"][0]["command"]["v"][2].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(j["drones"][0]["command"]["age_s"].get<double>(), 0.25);
  EXPECT_EQ(s.drones(), std::vector<std::string>{"drone3"});
}

TEST(LiveScene, GivenEstimatesThenThePositionCovarianceBlockAndTrackStateAreShown) {
  LiveScene s(LiveParams{});
  estimation::Snapshot snap;
  snap.stamp_s = 20.0;
  estimation::RelativeState t;
  t.drone = "drone2";
  t.p_rel_world_m = Vec3(4.0, 0.5, 0.0);
  t.covariance = estimation::Mat6::Identity() * 0.01;
  t.covariance(0, 1) = t.covariance(1, 0) = 0.002;
  t.covariance(3, 3) = 9.0;  // velocity block: not shown
  t.status = estimation::TrackStatus::kCoasting;
  t.age_s = 0.2;
  snap.tracks.push_back(t);
  s.on_estimates("drone1", snap);
  const auto e = s.snapshot(20.5)["drones"][0]["estimates"];
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0]["other"], "drone2");
  EXPECT_DOUBLE_EQ(e[0]["p_rel"][1].get<double>(), 0.5);
  ASSERT_EQ(e[0]["cov_p"].size(), 3u);
  EXPECT_DOUBLE_EQ(e[0]["cov_p"][0][1].get<double>(), 0.002);
  EXPECT_DOUBLE_EQ(e[0]["cov_p"][2][2].get<double>(), 0.01);
  EXPECT_FALSE(e[0]["tracked"].get<bool>());
  EXPECT_NEAR(e[0]["age_s"].get<double>(), 0.7, 1e-9);  // 0.5 s since the set + 0.2 s within it
}

TEST(LiveScene, GivenAHoverDecisionThenAHoverAlarmOpensAndClosesWhenTheDroneAvoidsAgain) {
  LiveScene s(LiveParams{});
  s.on_mocap(100.0, {body("drone1", -3.0), body("drone2", 3.0)});
  s.on_decision("drone1", decision(101.0, avoidance::Mode::kHoverNoOdometry));
  auto j = s.snapshot(101.0);
  ASSERT_EQ(j["alarms"]["active"].size(), 1u);
  EXPECT_EQ(j["alarms"]["active"][0]["kind"], "hover");
  EXPECT_EQ(j["alarms"]["active"][0]["who"], "drone1");
  EXPECT_EQ(j["alarms"]["active"][0]["reason"], "hover_no_odometry");
  EXPECT_DOUBLE_EQ(j["alarms"]["active"][0]["start_s"].get<double>(), 1.0);
  EXPECT_TRUE(j["drones"][0]["decision"]["hover"].get<bool>());
  s.on_decision("drone1", decision(101.5, avoidance::Mode::kHoverStaleRelative));  // the same hover goes on
  s.on_decision("drone1", decision(102.0, avoidance::Mode::kAvoiding));
  j = s.snapshot(102.0);
  EXPECT_TRUE(j["alarms"]["active"].empty());
  ASSERT_EQ(j["alarms"]["log"].size(), 1u);
  EXPECT_EQ(j["alarms"]["log"][0]["reason"], "hover_stale_relative");
  EXPECT_DOUBLE_EQ(j["alarms"]["log"][0]["end_s"].get<double>(), 2.0);
  EXPECT_EQ(j["counts"]["hovers"], 1);
  const auto& c = j["drones"][0]["decision"]["corrections"];
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0]["other"], "drone2");
  EXPECT_DOUBLE_EQ(c[0]["u"][1].get<double>(), 0.2);
}

TEST(LiveScene, GivenContactEllipsoidsOverlappingThenACollisionAlarmOpensAndClosesOnSeparation) {
  LiveParams p;
  p.contact = geometry::Ellipsoid{0.3, 0.15};  // touching at 0.6 m apart in x, 0.3 m in z
  LiveScene s(p);
  s.on_mocap(0.0, {body("drone1", -1.0), body("drone2", 1.0)});
  EXPECT_TRUE(s.snapshot(0.0)["alarms"]["active"].empty());
  s.on_mocap(0.1, {body("drone2", 0.29), body("drone1", -0.29)});  // 0.58 m < 0.6 m
  auto j = s.snapshot(0.1);
  ASSERT_EQ(j["alarms"]["active"].size(), 1u);
  EXPECT_EQ(j["alarms"]["active"][0]["kind"], "collision");
  EXPECT_EQ(j["alarms"]["active"][0]["who"], "drone1-drone2");
  s.on_mocap(0.2, {body("drone1", 0.0, 0.0, 2.0), body("drone2", 0.0, 0.0, 2.31)});  // 0.31 m above: clear
  j = s.snapshot(0.2);
  EXPECT_TRUE(j["alarms"]["active"].empty());
  EXPECT_DOUBLE_EQ(j["alarms"]["log"][0]["end_s"].get<double>(), 0.2);
  EXPECT_EQ(j["counts"]["collisions"], 1);
}

TEST(LiveScene, GivenMoreEndedAlarmsThanTheLogHoldsThenTheNewestAreKept) {
  LiveParams p;
  p.alarm_log_size = 2;
  LiveScene s(p);
  s.on_mocap(0.0, {body("drone1", 0.0)});
  for (int i = 0; i < 3; ++i) {
    s.on_decision("drone1", decision(1.0 + i, avoidance::Mode::kHoverNoPreferred));
    s.on_decision("drone1", decision(1.5 + i, avoidance::Mode::kAvoiding));
  }
  const auto log = s.snapshot(4.0)["alarms"]["log"];
  ASSERT_EQ(log.size(), 2u);
  EXPECT_DOUBLE_EQ(log[0]["start_s"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(log[1]["start_s"].get<double>(), 3.0);
}

TEST(LiveParams, GivenInvalidValuesThenConstructionThrowsNamingTheField) {
  LiveParams p;
  p.stale_after_s = 0.0;
  EXPECT_THROW({ LiveScene s(p); }, std::invalid_argument);
  p = LiveParams{};
  p.contact.radius_xy_m = -1.0;
  EXPECT_THROW({ LiveScene s(p); }, std::invalid_argument);
  try {
    LiveParams q;
    q.alarm_log_size = 0;
    LiveScene s(q);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("alarm_log_size"), std::string::npos);
  }
}

TEST(MeshSummary, GivenAMonitorReportThenTopicsRatesDeadlineMissesAndIsolationAreSummed) {
  const nlohmann::json report = {
      {"measured_s", 5.0},
      {"participants", nlohmann::json::array({{{"name", "a"}}, {{"name", "b"}}})},
      {"topics",
       {{{"topic", "rt/drone1/odometry"},
         {"type", "nav_msgs::msg::dds_::Odometry_"},
         {"writers", {"world/sim"}},
         {"readers", {"drone1/estimator", "drone1/avoidance"}},
         {"window_rate_hz", 59.5},
         {"max_gap_ms", 40.0},
         {"reader_deadline_misses", 2},
         {"writer_deadline_misses", 1},
         {"liveliness_losses", 0},
         {"rejected", 3},
         {"writers_lost", 0}},
        {{"topic", "rt/drone1/mesh/stats"}, {"type", "x"}, {"writers", {"p"}}, {"readers", nlohmann::json::array()}}}},
      {"isolation", {{"ok", false}, {"control_participants", 6}, {"violations", {{{"text", "drone2 reads drone1"}}}}}}};
  const auto j = mesh_summary(report);
  EXPECT_EQ(j["kind"], "mesh");
  EXPECT_EQ(j["participants"], 2);
  ASSERT_EQ(j["topics"].size(), 2u);
  EXPECT_EQ(j["topics"][0]["type"], "nav_msgs/Odometry");
  EXPECT_EQ(j["topics"][0]["readers"], 2);
  EXPECT_DOUBLE_EQ(j["topics"][0]["rate_hz"].get<double>(), 59.5);
  EXPECT_EQ(j["topics"][0]["deadline_misses"], 3);
  EXPECT_EQ(j["topics"][0]["rejected"], 3);
  EXPECT_TRUE(j["topics"][1]["rate_hz"].is_null());
  EXPECT_TRUE(j["topics"][1]["deadline_misses"].is_null());
  EXPECT_FALSE(j["isolation"]["ok"].get<bool>());
  EXPECT_EQ(j["isolation"]["violations"][0], "drone2 reads drone1");
}

TEST(ListenAddress, GivenHostAndPortThenParsedElseRefusedSayingWhy) {
  const ListenAddress a = parse_listen_address("127.0.0.1:8090");
  EXPECT_EQ(a.host, "127.0.0.1");
  EXPECT_EQ(a.port, 8090);
  EXPECT_EQ(a.text(), "127.0.0.1:8090");
  EXPECT_EQ(parse_listen_address("0.0.0.0:1").port, 1);
  for (const char* bad : {"8090", "localhost:8090", "127.0.0:80", "127.0.0.1.5:80", "256.0.0.1:80", "127.0.0.1:",
                          "127.0.0.1:0", "127.0.0.1:65536", "127.0.0.1:80x", ":80", "1..2.3:80"}) {
    EXPECT_THROW(parse_listen_address(bad), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace orcamesh::observe
