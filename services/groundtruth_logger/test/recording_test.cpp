// What the logger records, from its options and a scenario: drones, seed, tag owners, the rig's
// cameras; its counters line reads back with the project's parser.
#include "orcamesh/groundtruth_logger/recording.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "orcamesh/node/counters.hpp"

namespace orcamesh::groundtruth_logger {
namespace {

const std::string kScenario = ORCAMESH_SCENARIO;
const std::string kRigScenario = ORCAMESH_RIG_SCENARIO;

TEST(Recording, GivenAScenarioThenItsDronesSeedAndEveryTagOwnerAreRecorded) {
  RecordingOptions o;
  o.scenario_path = kScenario;
  o.notes = std::string("a note on the run");
  const Recording r = make_recording(o);
  ASSERT_EQ(r.drones, (std::vector<std::string>{"drone1", "drone2"}));
  ASSERT_EQ(r.meta.drones.size(), 2u);
  EXPECT_EQ(r.meta.drones[1].first, "drone2");
  EXPECT_EQ(r.meta.seed, 1u);
  EXPECT_EQ(r.meta.notes, "a note on the run");
  EXPECT_EQ(r.meta.scenario, kScenario);
  EXPECT_EQ(r.tag_to_drone.size(), 8u);  // default tags: 4 per drone, ids 4 i + face
  EXPECT_EQ(r.tag_to_drone.at(0), "drone1");
  EXPECT_EQ(r.tag_to_drone.at(7), "drone2");
  EXPECT_TRUE(r.rig_cameras.empty()) << "no rig: camera 0 alone";
}

TEST(Recording, GivenAScenarioWithARigThenItsCameraNamesInRigOrder) {
  RecordingOptions o;
  o.scenario_path = kRigScenario;
  const Recording r = make_recording(o);
  EXPECT_EQ(r.drones, (std::vector<std::string>{"drone1", "drone2"}));
  EXPECT_EQ(r.rig_cameras, (std::vector<std::string>{"front", "left", "right"}));
  EXPECT_EQ(r.meta.seed, 5u);
}

TEST(Recording, GivenDronesAndASeedThenOnlyThoseDronesAndThatSeed) {
  RecordingOptions o;
  o.scenario_path = kScenario;
  o.drones = {"drone2"};
  o.seed = 42;
  const Recording r = make_recording(o);
  EXPECT_EQ(r.drones, (std::vector<std::string>{"drone2"}));
  ASSERT_EQ(r.meta.drones.size(), 1u);
  EXPECT_EQ(r.meta.drones[0].first, "drone2");
  EXPECT_EQ(r.meta.seed, 42u);
  EXPECT_EQ(r.tag_to_drone.size(), 8u);  // every tag of the scene still has its owner
}

TEST(Recording, GivenNoScenarioThenTheNamedDronesWithTheDefaultBodyAndNoneIsAnError) {
  RecordingOptions o;
  o.drones = {"a", "b"};
  const Recording r = make_recording(o);
  EXPECT_EQ(r.drones, o.drones);
  EXPECT_EQ(r.meta.drones.size(), 2u);
  EXPECT_TRUE(r.tag_to_drone.empty());
  EXPECT_THROW(make_recording(RecordingOptions{}), std::invalid_argument);
}

TEST(Recording, TheDetectionsTargetIsTheNamedDroneElseTheTagsOwnerElseEmpty) {
  const std::map<int, std::string> tags = {{4, "drone2"}};
  EXPECT_EQ(detection_target("drone3", 4, tags), "drone3");
  EXPECT_EQ(detection_target("", 4, tags), "drone2");
  EXPECT_EQ(detection_target("", 5, tags), "");
}

TEST(Recording, TheCountersLineReadsBackWithTheProjectsParser) {
  scoring::logdb::WriterCounters c;
  c.closing_row_written = true;
  const auto line = node::parse_counters_line(counters_line("drone1", c, 42));
  ASSERT_TRUE(line);
  EXPECT_EQ(line->service, "groundtruth_logger");
  EXPECT_EQ(line->drone, "drone1");
  EXPECT_EQ(line->get("closing_row_written"), 1.0);
  EXPECT_EQ(line->get("rejected_samples"), 42.0);
}

}  // namespace
}  // namespace orcamesh::groundtruth_logger
