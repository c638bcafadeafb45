#include "orcamesh/observe/graph.hpp"

#include <gtest/gtest.h>

namespace orcamesh::observe {
namespace {

// A small mesh: world (sim, pilot of drone1), drone1 and drone2 control paths.
class MeshGraph {
 public:
  std::string participant(const std::string& name, const std::string& drone, const std::string& host) {
    ParticipantInfo p;
    p.guid_prefix = "p" + std::to_string(g.participants.size());
    p.name = name;
    p.drone = drone;
    p.host = host;
    g.participants.push_back(p);
    return p.guid_prefix;
  }
  void endpoint(const std::string& prefix, bool writer, const std::string& topic, const std::string& type = "T") {
    EndpointInfo e;
    e.guid = prefix + "|" + std::to_string(g.endpoints.size());
    e.participant_guid_prefix = prefix;
    e.is_writer = writer;
    e.topic = topic;
    e.type = type;
    g.endpoints.push_back(e);
  }
  Graph g;
};

MeshGraph clean_mesh() {
  MeshGraph m;
  const auto sim = m.participant("world/sim", "world", "hw");
  const auto pilot = m.participant("drone1/pilot", "drone1", "hw");
  for (const std::string d : {"drone1", "drone2"}) {
    m.endpoint(sim, true, "rt/" + d + "/camera/image", "Image");
    m.endpoint(sim, true, "rt/" + d + "/odometry", "Odometry");
    m.endpoint(sim, false, "rt/" + d + "/cmd_velocity", "Twist");
    const auto det = m.participant(d + "/detector", d, "h-" + d);
    const auto est = m.participant(d + "/estimator", d, "h-" + d);
    const auto avo = m.participant(d + "/avoidance", d, "h-" + d);
    m.endpoint(det, false, "rt/" + d + "/camera/image", "Image");
    m.endpoint(det, true, "rt/" + d + "/detections", "Det");
    m.endpoint(est, false, "rt/" + d + "/detections", "Det");
    m.endpoint(est, false, "rt/" + d + "/odometry", "Odometry");
    m.endpoint(est, false, "rt/" + d + "/cmd_velocity", "Twist");
    m.endpoint(est, true, "rt/" + d + "/relative_states", "Rel");
    m.endpoint(avo, false, "rt/" + d + "/relative_states", "Rel");
    m.endpoint(avo, false, "rt/" + d + "/preferred_velocity", "Twist");
    m.endpoint(avo, true, "rt/" + d + "/cmd_velocity", "Twist");
  }
  m.endpoint(pilot, true, "rt/drone1/preferred_velocity", "Twist");
  m.endpoint(sim, true, "rt/world/mocap", "Mocap");
  return m;
}

TEST(Isolation, CleanMeshPassesAndChecksEveryControlReader) {
  const MeshGraph m = clean_mesh();
  const IsolationResult r = check_isolation(m.g);
  EXPECT_TRUE(r.ok()) << (r.violations.empty() ? "" : r.violations[0].describe());
  EXPECT_EQ(r.control_participants, 6);
  EXPECT_EQ(r.control_readers, 12);
  // Every reader but drone2's preferred_velocity (no pilot in this graph) has one writer;
  // cmd_velocity has the avoidance as writer for the estimator.
  EXPECT_EQ(r.matches_checked, 11);
}

TEST(Isolation, CertifiedIdentityDecides_AParticipantCannotPassAsAnotherDronesService) {
  // A writer certified as drone2's avoidance that calls itself drone1/avoidance (and
  // announces namespace drone1) writes drone1's relative states: judged by its certificate,
  // drone1's avoidance reads a topic of its own namespace from drone2.
  MeshGraph m = clean_mesh();
  const auto liar = m.participant("drone1/avoidance", "drone1", "h-x");
  m.g.participants.back().identity = "drone2.avoidance";
  m.endpoint(liar, true, "rt/drone1/relative_states", "Rel");
  const IsolationResult judged = check_isolation(m.g);
  ASSERT_EQ(judged.violations.size(), 1u);
  EXPECT_EQ(judged.violations[0].writer_participant, "drone2/avoidance");
  EXPECT_EQ(judged.violations[0].writer_drone, "drone2");
  bool warned = false;
  for (const auto& w : judged.warnings) warned = warned || w.find("certified as drone2.avoidance") != std::string::npos;
  EXPECT_TRUE(warned);
  // Without the certificate the same graph passes: the announced names alone cannot tell.
  m.g.participants.back().identity.clear();
  EXPECT_TRUE(check_isolation(m.g).ok());
}

TEST(Isolation, ReaderOfAnotherDronesTopicIsNamedWithBothEnds) {
  MeshGraph m = clean_mesh();
  const auto spy = m.g.participants[2].guid_prefix;  // drone1/detector
  ASSERT_EQ(m.g.participants[2].name, "drone1/detector");
  m.endpoint(spy, false, "rt/drone2/detections", "Det");
  const IsolationResult r = check_isolation(m.g);
  ASSERT_EQ(r.violations.size(), 1u);
  const Violation& v = r.violations[0];
  EXPECT_EQ(v.reader_participant, "drone1/detector");
  EXPECT_EQ(v.writer_participant, "drone2/detector");
  EXPECT_EQ(v.topic, "rt/drone2/detections");
  EXPECT_NE(v.describe().find("drone1/detector (host h-drone1) reads rt/drone2/detections from drone2/detector (host h-drone2)"),
            std::string::npos)
      << v.describe();
}

TEST(Isolation, WriterOfAnotherDroneIntoOwnNamespaceIsAViolation) {
  MeshGraph m = clean_mesh();
  // drone2's avoidance publishes into drone1's relative states.
  const auto rogue = m.g.participants[m.g.participants.size() - 1].guid_prefix;
  ASSERT_EQ(m.g.participants.back().name, "drone2/avoidance");
  m.endpoint(rogue, true, "rt/drone1/relative_states", "Rel");
  const IsolationResult r = check_isolation(m.g);
  ASSERT_EQ(r.violations.size(), 1u);
  EXPECT_EQ(r.violations[0].reader_participant, "drone1/avoidance");
  EXPECT_EQ(r.violations[0].writer_participant, "drone2/avoidance");
  EXPECT_NE(r.violations[0].reason.find("drone2"), std::string::npos);
}

TEST(Isolation, ControlPathReadingGroundTruthIsAViolation) {
  MeshGraph m = clean_mesh();
  m.endpoint(m.g.participants[3].guid_prefix, false, "rt/world/mocap", "Mocap");  // drone1/estimator
  const IsolationResult r = check_isolation(m.g);
  ASSERT_EQ(r.violations.size(), 1u);
  EXPECT_NE(r.violations[0].reason.find("ground truth"), std::string::npos);
}

TEST(Isolation, UnmatchedForeignReaderIsAWarningNotAViolation) {
  MeshGraph m = clean_mesh();
  m.endpoint(m.g.participants[3].guid_prefix, false, "rt/drone7/detections", "Det");
  const IsolationResult r = check_isolation(m.g);
  EXPECT_TRUE(r.ok());
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("rt/drone7/detections"), std::string::npos);
}

TEST(Isolation, DifferentTypeOnSameTopicDoesNotMatch) {
  MeshGraph m = clean_mesh();
  m.endpoint(m.g.participants.back().guid_prefix, true, "rt/drone1/relative_states", "OtherType");
  EXPECT_TRUE(check_isolation(m.g).ok());
}

TEST(Isolation, ObserversAndPilotsAreNotCheckedAsControlPath) {
  MeshGraph m = clean_mesh();
  const auto logger = m.participant("world/groundtruth_logger", "world", "hw");
  m.endpoint(logger, false, "rt/drone1/detections", "Det");
  m.endpoint(logger, false, "rt/drone2/detections", "Det");
  EXPECT_TRUE(check_isolation(m.g).ok());
}

TEST(TopicLinks, ListWritersAndReadersPerTopicWithoutTheLocalParticipant) {
  MeshGraph m = clean_mesh();
  const auto mon = m.participant("world/monitor", "world", "hw");
  m.g.participants.back().local = true;
  m.endpoint(mon, false, "rt/drone1/odometry", "Odometry");
  const auto links = topic_links(m.g);
  const TopicLinks* odo = nullptr;
  for (const auto& l : links)
    if (l.topic == "rt/drone1/odometry") odo = &l;
  ASSERT_NE(odo, nullptr);
  EXPECT_EQ(odo->writers, (std::vector<std::string>{"world/sim"}));
  EXPECT_EQ(odo->readers, (std::vector<std::string>{"drone1/estimator"}));
}

TEST(SplitTopic, OnlyRosStyleNamesSplit) {
  std::string ns, rest;
  EXPECT_TRUE(split_topic("rt/drone1/camera/image", ns, rest));
  EXPECT_EQ(ns, "drone1");
  EXPECT_EQ(rest, "camera/image");
  EXPECT_FALSE(split_topic("drone1/odometry", ns, rest));
  EXPECT_FALSE(split_topic("rt//x", ns, rest));
  EXPECT_FALSE(split_topic("rt/drone1", ns, rest));
}

}  // namespace
}  // namespace orcamesh::observe
