// The world's start gate on hand-made discovery graphs: what each need asks for, identities
// before names, the simulator's own participant and other participants' endpoints not counted.
#include "orcamesh/sim/start_gate.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

namespace orcamesh::sim {
namespace {

world::Scenario two_drones(bool second_cooperative = true) {
  world::Scenario sc;
  sc.drones.resize(2);
  sc.drones[0].name = "drone1";
  sc.drones[1].name = "drone2";
  sc.drones[1].cooperative = second_cooperative;
  return sc;
}

struct Graph {
  mesh::DiscoveryGraph g;
  int next = 0;
  // A participant named `name` (and certified as `identity`) with one endpoint.
  std::string join(const std::string& name, const std::string& identity = "") {
    mesh::DiscoveredParticipant p;
    p.guid_prefix = "prefix" + std::to_string(next++);
    p.name = name;
    p.identity = identity;
    g.participants.push_back(p);
    return p.guid_prefix;
  }
  void endpoint(const std::string& prefix, bool writer, const std::string& topic) {
    mesh::DiscoveredEndpoint e;
    e.participant_guid_prefix = prefix;
    e.is_writer = writer;
    e.topic = topic;
    g.endpoints.push_back(e);
  }
  void drone(const std::string& d) {
    endpoint(join(d + "/detector"), false, "rt/" + d + "/camera/image");
    endpoint(join(d + "/estimator"), false, "rt/" + d + "/odometry");
    endpoint(join(d + "/avoidance"), true, "rt/" + d + "/cmd_velocity");
  }
};

TEST(StartGate, GivenNoNeedsThenNothingIsMissing) {
  EXPECT_TRUE(missing_for_start(two_drones(), {}, {}).empty());
  EXPECT_FALSE(parse_start_gate_needs("").any());
  EXPECT_FALSE(parse_start_gate_needs("none").any());
}

TEST(StartGate, GivenAnEmptyMeshThenEveryNeededEndpointIsMissingByName) {
  const auto missing = missing_for_start(two_drones(), parse_start_gate_needs("drones,pilots,logger"), {});
  ASSERT_EQ(missing.size(), 3u * 2 + 2 + 1);
  EXPECT_EQ(missing.front(), "drone1/detector reading rt/drone1/camera/image");
  EXPECT_EQ(missing.back(), "world/groundtruth_logger reading rt/world/mocap");
}

TEST(StartGate, GivenEveryDronesServicesThenTheDronesNeedIsMetAndANonCooperativeDroneNeedsNone) {
  Graph g;
  g.drone("drone1");
  EXPECT_TRUE(missing_for_start(two_drones(false), parse_start_gate_needs("drones"), g.g).empty());
  const auto missing = missing_for_start(two_drones(true), parse_start_gate_needs("drones"), g.g);
  ASSERT_EQ(missing.size(), 3u);
  EXPECT_EQ(missing[2], "drone2/avoidance writing rt/drone2/cmd_velocity");
}

TEST(StartGate, GivenTheRightParticipantWithTheWrongEndpointOrAnotherParticipantWithTheRightOneThenStillMissing) {
  Graph g;
  g.endpoint(g.join("drone1/detector"), true, "rt/drone1/camera/image");  // a writer, not a reader
  g.endpoint(g.join("world/monitor"), false, "rt/drone1/camera/image");   // not the detector
  const auto missing = missing_for_start(two_drones(false), parse_start_gate_needs("drones"), g.g);
  ASSERT_FALSE(missing.empty());
  EXPECT_EQ(missing.front(), "drone1/detector reading rt/drone1/camera/image");
}

TEST(StartGate, GivenACertifiedIdentityThenItDecidesNotTheNameTheParticipantGives) {
  Graph g;
  // Calls itself drone1's pilot, certified as drone2's: counts as drone2's pilot only.
  g.endpoint(g.join("drone1/pilot", "drone2.pilot"), false, "rt/world/mocap");
  const auto missing = missing_for_start(two_drones(), parse_start_gate_needs("pilots"), g.g);
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_EQ(missing[0], "drone1/pilot reading rt/world/mocap");
}

TEST(StartGate, GivenTheSimulatorsOwnParticipantThenItsEndpointsDoNotCount) {
  Graph g;
  g.endpoint(g.join("world/groundtruth_logger"), false, "rt/world/mocap");
  g.g.participants.back().local = true;
  EXPECT_EQ(missing_for_start(two_drones(), parse_start_gate_needs("logger"), g.g).size(), 1u);
}

TEST(StartGate, GivenAnUnknownItemThenParsingThrowsNamingTheOptionAndTheItem) {
  try {
    parse_start_gate_needs("drones,pilot");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--start-gate: unknown item 'pilot'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_start_gate_needs("drones,"), std::invalid_argument);
  const StartGateNeeds all = parse_start_gate_needs("logger,pilots,drones");
  EXPECT_TRUE(all.drones && all.pilots && all.logger);
}

}  // namespace
}  // namespace orcamesh::sim
