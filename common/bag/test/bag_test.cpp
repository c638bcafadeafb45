// The bag writer and reader against rosbag2's sqlite3 format (rosbag2.hpp): the schema of the
// .db3 as rosbag2's SqliteStorage (schema version 4) creates it, metadata.yaml as rosbag2's
// BagMetadata (version 9) encodes it, and every message back.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "orcamesh/bag/reader.hpp"
#include "orcamesh/bag/writer.hpp"
#include "orcamesh/testing/scratch_dir.hpp"

namespace fs = std::filesystem;
using namespace orcamesh::bag;

namespace {

fs::path fresh_dir(const std::string& name) {
  static const orcamesh::testing::ScratchDir scratch("orcamesh_bag_test");  // removed at exit
  const fs::path& base = scratch.path();
  const fs::path d = base / name;
  fs::remove_all(d);
  return d;
}

std::vector<TopicInfo> two_topics() {
  OfferedQos control;
  control.deadline_s = 0.1;
  control.manual_by_topic = true;
  control.liveliness_lease_s = 0.5;
  OfferedQos latched;
  latched.transient_local = true;
  return {{"/drone1/cmd_velocity", "geometry_msgs/msg/TwistStamped", control},
          {"/drone1/avoidance/status", "orcamesh_msgs/msg/AvoidanceStatus", latched}};
}

// A definition of the first topic's type only: the second gets rosbag2's empty row.
std::vector<MessageDefinition> one_definition() {
  return {{"geometry_msgs/msg/TwistStamped", "ros2idl", std::string(80, '=') + "\nIDL: geometry_msgs/msg/TwistStamped\nmodule x {};\n",
           "RIHS01_" + std::string(64, 'a')}};
}

std::vector<std::uint8_t> payload(int i) { return {0x00, 0x01, 0x00, 0x00, static_cast<std::uint8_t>(i), 0xab}; }

// Columns of a table as (name, declared type, not null, primary key).
std::vector<std::string> columns(sqlite3* db, const std::string& table) {
  std::vector<std::string> out;
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, ("PRAGMA table_info(" + table + ")").c_str(), -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW) {
    out.push_back(std::string(reinterpret_cast<const char*>(sqlite3_column_text(s, 1))) + " " +
                  reinterpret_cast<const char*>(sqlite3_column_text(s, 2)) + (sqlite3_column_int(s, 3) ? " NOT NULL" : "") +
                  (sqlite3_column_int(s, 5) ? " PK" : ""));
  }
  sqlite3_finalize(s);
  return out;
}

std::string scalar(sqlite3* db, const std::string& sql) {
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr);
  std::string v = sqlite3_step(s) == SQLITE_ROW && sqlite3_column_text(s, 0)
                      ? reinterpret_cast<const char*>(sqlite3_column_text(s, 0))
                      : "<none>";
  sqlite3_finalize(s);
  return v;
}

struct WrittenBag {
  fs::path dir;
  BagCounters counters;
};
WrittenBag write_bag(const std::string& name) {
  WrittenBag b{fresh_dir(name), {}};
  BagWriter w(b.dir.string(), two_topics(), {{"orcamesh.seed", "7"}}, one_definition());
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(w.write(0, 1'000'000'000'000 + i * 10'000'000, payload(i)));
  EXPECT_TRUE(w.write(1, 1'000'000'000'005, payload(100)));
  b.counters = w.close();
  return b;
}

}  // namespace

TEST(BagWriter, GivenMessagesOfTwoTopics_WhenClosed_ThenTheDb3HasRosbag2sSchemaVersion4Tables) {
  const WrittenBag b = write_bag("schema");
  ASSERT_TRUE(b.counters.metadata_written) << b.counters.last_error;
  const fs::path db3 = b.dir / "schema_0.db3";
  ASSERT_TRUE(fs::exists(db3));
  EXPECT_FALSE(fs::exists(b.dir / "schema_0.db3-wal")) << "left in WAL mode";
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db3.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  std::set<std::string> tables;
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "SELECT name FROM sqlite_master WHERE type='table'", -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW) tables.insert(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)));
  sqlite3_finalize(s);
  EXPECT_EQ(tables, (std::set<std::string>{"schema", "metadata", "topics", "message_definitions", "messages"}));
  EXPECT_EQ(columns(db, "schema"), (std::vector<std::string>{"schema_version INTEGER PK", "ros_distro TEXT NOT NULL"}));
  EXPECT_EQ(columns(db, "metadata"), (std::vector<std::string>{"id INTEGER PK", "metadata_version INTEGER NOT NULL",
                                                               "metadata TEXT NOT NULL"}));
  EXPECT_EQ(columns(db, "topics"),
            (std::vector<std::string>{"id INTEGER PK", "name TEXT NOT NULL", "type TEXT NOT NULL",
                                      "serialization_format TEXT NOT NULL", "offered_qos_profiles TEXT NOT NULL",
                                      "type_description_hash TEXT NOT NULL"}));
  EXPECT_EQ(columns(db, "message_definitions"),
            (std::vector<std::string>{"id INTEGER PK", "topic_type TEXT NOT NULL", "encoding TEXT NOT NULL",
                                      "encoded_message_definition TEXT NOT NULL", "type_description_hash TEXT NOT NULL"}));
  EXPECT_EQ(columns(db, "messages"), (std::vector<std::string>{"id INTEGER PK", "topic_id INTEGER NOT NULL",
                                                               "timestamp INTEGER NOT NULL", "data BLOB NOT NULL"}));
  EXPECT_EQ(scalar(db, "SELECT name FROM sqlite_master WHERE type='index' AND tbl_name='messages'"), "timestamp_idx");
  EXPECT_EQ(scalar(db, "SELECT schema_version || ' ' || ros_distro FROM schema"), "4 jazzy");
  EXPECT_EQ(scalar(db, "SELECT count(*) FROM messages"), "6");
  EXPECT_EQ(scalar(db, "SELECT group_concat(name || ' ' || type || ' ' || serialization_format, ';') FROM topics"),
            "/drone1/cmd_velocity geometry_msgs/msg/TwistStamped cdr;"
            "/drone1/avoidance/status orcamesh_msgs/msg/AvoidanceStatus cdr");
  EXPECT_EQ(scalar(db, "SELECT hex(data) FROM messages WHERE id = 1"), "0001000000AB");
  EXPECT_EQ(scalar(db, "SELECT metadata_version FROM metadata"), "9");
  // The metadata row is metadata.yaml's content without its top-level key.
  const YAML::Node row = YAML::Load(scalar(db, "SELECT metadata FROM metadata"));
  const YAML::Node file = YAML::LoadFile((b.dir / "metadata.yaml").string())["rosbag2_bagfile_information"];
  EXPECT_EQ(YAML::Dump(row), YAML::Dump(file));
  // Offered QoS in version 9's form: rmw's names, durations {sec, nsec}, infinite as rmw's.
  const YAML::Node qos = YAML::Load(scalar(db, "SELECT offered_qos_profiles FROM topics WHERE id = 1"));
  ASSERT_TRUE(qos.IsSequence());
  EXPECT_EQ(qos[0]["history"].as<std::string>(), "keep_last");
  EXPECT_EQ(qos[0]["depth"].as<int>(), 1);
  EXPECT_EQ(qos[0]["reliability"].as<std::string>(), "reliable");
  EXPECT_EQ(qos[0]["durability"].as<std::string>(), "volatile");
  EXPECT_EQ(qos[0]["deadline"]["sec"].as<long long>(), 0);
  EXPECT_EQ(qos[0]["deadline"]["nsec"].as<long long>(), 100000000);
  EXPECT_EQ(qos[0]["lifespan"]["sec"].as<long long>(), 9223372036LL);
  EXPECT_EQ(qos[0]["lifespan"]["nsec"].as<long long>(), 854775807LL);
  EXPECT_EQ(qos[0]["liveliness"].as<std::string>(), "manual_by_topic");
  EXPECT_EQ(qos[0]["avoid_ros_namespace_conventions"].as<bool>(), false);
  sqlite3_close(db);
}

TEST(BagWriter, GivenMessagesOfTwoTopics_WhenClosed_ThenMetadataYamlHasEveryRosbag2FieldWithTheCounts) {
  const WrittenBag b = write_bag("meta");
  const YAML::Node n = YAML::LoadFile((b.dir / "metadata.yaml").string())["rosbag2_bagfile_information"];
  ASSERT_TRUE(n.IsMap());
  std::vector<std::string> keys;
  for (const auto& kv : n) keys.push_back(kv.first.as<std::string>());
  EXPECT_EQ(keys, (std::vector<std::string>{"version", "storage_identifier", "duration", "starting_time",
                                            "message_count", "topics_with_message_count", "compression_format",
                                            "compression_mode", "relative_file_paths", "files", "custom_data",
                                            "ros_distro"}));
  EXPECT_EQ(n["version"].as<int>(), 9);
  EXPECT_EQ(n["storage_identifier"].as<std::string>(), "sqlite3");
  EXPECT_EQ(n["starting_time"]["nanoseconds_since_epoch"].as<long long>(), 1'000'000'000'000LL);
  EXPECT_EQ(n["duration"]["nanoseconds"].as<long long>(), 40'000'000LL);
  EXPECT_EQ(n["message_count"].as<int>(), 6);
  EXPECT_EQ(n["compression_format"].as<std::string>(), "");
  EXPECT_EQ(n["compression_mode"].as<std::string>(), "");
  EXPECT_EQ(n["relative_file_paths"].as<std::vector<std::string>>(), std::vector<std::string>{"meta_0.db3"});
  ASSERT_EQ(n["files"].size(), 1u);
  EXPECT_EQ(n["files"][0]["path"].as<std::string>(), "meta_0.db3");
  EXPECT_EQ(n["files"][0]["message_count"].as<int>(), 6);
  EXPECT_EQ(n["files"][0]["duration"]["nanoseconds"].as<long long>(), 40'000'000LL);
  EXPECT_EQ(n["custom_data"]["orcamesh.seed"].as<std::string>(), "7");
  ASSERT_EQ(n["topics_with_message_count"].size(), 2u);
  const YAML::Node t0 = n["topics_with_message_count"][0];
  EXPECT_EQ(t0["message_count"].as<int>(), 5);
  EXPECT_EQ(t0["topic_metadata"]["name"].as<std::string>(), "/drone1/cmd_velocity");
  EXPECT_EQ(t0["topic_metadata"]["type"].as<std::string>(), "geometry_msgs/msg/TwistStamped");
  EXPECT_EQ(t0["topic_metadata"]["serialization_format"].as<std::string>(), "cdr");
  EXPECT_TRUE(t0["topic_metadata"]["offered_qos_profiles"].IsSequence());
  EXPECT_EQ(t0["topic_metadata"]["type_description_hash"].as<std::string>(), "RIHS01_" + std::string(64, 'a'));
  EXPECT_EQ(n["topics_with_message_count"][1]["topic_metadata"]["type_description_hash"].as<std::string>(), "");
  EXPECT_EQ(n["topics_with_message_count"][1]["topic_metadata"]["offered_qos_profiles"][0]["durability"].as<std::string>(),
            "transient_local");
}

TEST(BagReader, GivenAWrittenBag_WhenRead_ThenEveryMessageComesBackInOrderWithItsTopicAndQos) {
  const WrittenBag b = write_bag("read");
  const BagReader r(b.dir.string());
  EXPECT_EQ(r.metadata().message_count, 6u);
  EXPECT_EQ(r.metadata().custom_data.at("orcamesh.seed"), "7");
  const auto topics = r.topics();
  ASSERT_EQ(topics.size(), 2u);
  EXPECT_DOUBLE_EQ(topics[0].qos.deadline_s, 0.1);
  EXPECT_DOUBLE_EQ(topics[0].qos.liveliness_lease_s, 0.5);
  EXPECT_TRUE(topics[0].qos.manual_by_topic);
  EXPECT_DOUBLE_EQ(topics[1].qos.deadline_s, 0.0);  // infinite
  EXPECT_TRUE(topics[1].qos.transient_local);
  std::vector<std::string> seen;
  r.for_each_message([&](const BagMessage& m) {
    seen.push_back(m.topic->name + "@" + std::to_string(m.timestamp_ns) + "#" + std::to_string(m.data.at(4)));
  });
  EXPECT_EQ(seen, (std::vector<std::string>{
                      "/drone1/cmd_velocity@1000000000000#0", "/drone1/cmd_velocity@1000010000000#1",
                      "/drone1/cmd_velocity@1000020000000#2", "/drone1/cmd_velocity@1000030000000#3",
                      "/drone1/cmd_velocity@1000040000000#4", "/drone1/avoidance/status@1000000000005#100"}));
}

TEST(BagWriter, GivenADefinitionOfOneOfTwoTopicTypes_WhenWritten_ThenEachTypeHasOneRowAndItsTopicsItsHash) {
  const fs::path d = fresh_dir("defs");
  auto topics = two_topics();
  topics.push_back({"/drone2/cmd_velocity", "geometry_msgs/msg/TwistStamped", {}});  // a type twice: one row
  {
    BagWriter w(d.string(), topics, {}, one_definition());
    w.close();
  }
  const BagReader r(d.string());
  const auto defs = r.message_definitions();
  ASSERT_EQ(defs.size(), 2u);
  EXPECT_EQ(defs[0].topic_type, "geometry_msgs/msg/TwistStamped");
  EXPECT_EQ(defs[0].encoding, "ros2idl");
  EXPECT_EQ(defs[0].encoded_message_definition, one_definition()[0].encoded_message_definition);
  EXPECT_EQ(defs[0].type_description_hash, one_definition()[0].type_description_hash);
  // rosbag2's row for a type it has no definition of.
  EXPECT_EQ(defs[1].topic_type, "orcamesh_msgs/msg/AvoidanceStatus");
  EXPECT_EQ(defs[1].encoding + defs[1].encoded_message_definition + defs[1].type_description_hash, "");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2((d / "defs_0.db3").c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  EXPECT_EQ(scalar(db, "SELECT group_concat(name || '=' || type_description_hash, ';') FROM topics"),
            "/drone1/cmd_velocity=RIHS01_" + std::string(64, 'a') + ";/drone1/avoidance/status=;/drone2/cmd_velocity=RIHS01_" +
                std::string(64, 'a'));
  sqlite3_close(db);
  const auto twice = {one_definition()[0], one_definition()[0]};
  EXPECT_THROW(BagWriter(fresh_dir("twice").string(), topics, {}, twice), std::invalid_argument);
}

TEST(BagWriter, GivenAFullQueue_WhenWritten_ThenTheMessageIsDroppedAndCountedNotWritten) {
  const fs::path d = fresh_dir("full");
  BagWriterParams p;
  p.max_queued_bytes = 10;
  p.max_batch_delay_s = 60;  // nothing committed before close()
  BagWriter w(d.string(), two_topics(), {}, {}, p);
  EXPECT_TRUE(w.write(0, 1, payload(1)));
  EXPECT_FALSE(w.write(0, 2, payload(2)));  // 6 + 6 > 10
  const BagCounters c = w.close();
  EXPECT_EQ(c.written, (std::vector<std::uint64_t>{1, 0}));
  EXPECT_EQ(c.dropped, (std::vector<std::uint64_t>{1, 0}));
  EXPECT_FALSE(w.write(1, 3, payload(3)));  // after close
  EXPECT_EQ(w.counters().dropped[1], 1u);
  EXPECT_EQ(BagReader(d.string()).metadata().message_count, 1u);
}

TEST(BagWriter, GivenAnExistingFolder_WhenABagIsCreatedThere_ThenItThrowsNamingTheFolder) {
  const fs::path d = fresh_dir("exists");
  fs::create_directories(d);
  try {
    BagWriter w(d.string(), two_topics(), {}, {});
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(d.string()), std::string::npos) << e.what();
  }
}

TEST(BagReader, GivenAFolderWithoutMetadata_WhenOpened_ThenItThrowsNamingMetadataYaml) {
  const fs::path d = fresh_dir("nometa");
  fs::create_directories(d);
  try {
    BagReader r(d.string());
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("metadata.yaml"), std::string::npos) << e.what();
  }
}

TEST(Rosbag2Names, DdsTypeNamesBecomeRos2TypeNames) {
  EXPECT_EQ(ros2_type_name("geometry_msgs::msg::dds_::TwistStamped_"), "geometry_msgs/msg/TwistStamped");
  EXPECT_EQ(ros2_type_name("orcamesh_msgs::msg::dds_::MocapFrame_"), "orcamesh_msgs/msg/MocapFrame");
  EXPECT_EQ(ros2_type_name("NotRos"), "NotRos");
}
