// The logger's ROS 2 bag, without DDS: samples put into a bag through BagSink (as the readers
// do) and replayed (bag_replay.hpp) give the same rows, in the same order, as the same samples
// pushed straight into a database (rows.hpp, as the live logger does); the bag's topics, names,
// types and run metadata; every message decodes and encodes again to its bytes.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "orcamesh/bag/reader.hpp"
#include "orcamesh/groundtruth_logger/bag_replay.hpp"
#include "orcamesh/groundtruth_logger/bag_topics.hpp"
#include "orcamesh/groundtruth_logger/rows.hpp"
#include "orcamesh/mesh/topics.hpp"

namespace orcamesh::groundtruth_logger {
namespace {

namespace fs = std::filesystem;
namespace logdb = scoring::logdb;
namespace topics = mesh::topics;

fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / ("orcamesh_bag_replay_test_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Recording two_drones() {
  RecordingOptions o;
  o.drones = {"drone1", "drone2"};
  o.seed = 11;
  o.notes = "bag replay test";
  Recording r = make_recording(o);
  r.tag_to_drone = {{0, "drone1"}, {4, "drone2"}};
  return r;
}

builtin_interfaces::msg::Time stamp(double t) {
  builtin_interfaces::msg::Time s;
  s.sec(static_cast<std::int32_t>(t));
  s.nanosec(static_cast<std::uint32_t>((t - static_cast<std::int32_t>(t)) * 1e9));
  return s;
}

// Every table's rows as text, in rowid order.
std::string dump(const std::string& db, const std::string& table) {
  sqlite3* h = nullptr;
  sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(h, ("SELECT * FROM " + table + " ORDER BY rowid").c_str(), -1, &s, nullptr);
  std::string out;
  while (sqlite3_step(s) == SQLITE_ROW) {
    for (int i = 0; i < sqlite3_column_count(s); ++i) {
      const auto* t = sqlite3_column_text(s, i);
      out += (t ? reinterpret_cast<const char*>(t) : "NULL") + std::string("|");
    }
    out += "\n";
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return out;
}

// A short flight's samples: mocap, each drone's detections, states, velocities and status.
struct Flight {
  std::vector<orcamesh_msgs::msg::MocapFrame> mocap;
  std::vector<std::pair<std::string, orcamesh_msgs::msg::Detections>> detections;
  std::vector<std::pair<std::string, orcamesh_msgs::msg::RelativeStates>> states;
  std::vector<std::pair<std::string, geometry_msgs::msg::TwistStamped>> commands;
  std::vector<std::pair<std::string, orcamesh_msgs::msg::AvoidanceStatus>> status;
};
Flight flight() {
  Flight f;
  for (int k = 0; k < 20; ++k) {
    const double t = 1000.0 + 0.05 * k;
    orcamesh_msgs::msg::MocapFrame m;
    m.header().stamp(stamp(t));
    m.header().frame_id("world");
    for (int i = 0; i < 2; ++i) {
      orcamesh_msgs::msg::MocapBody b;
      b.name(i == 0 ? "drone1" : "drone2");
      b.pose_world_body().position().x(i == 0 ? -3.0 + 0.04 * k : 3.0 - 0.04 * k);
      b.pose_world_body().orientation().w(1.0);
      b.v_world().x(i == 0 ? 0.8 : -0.8);
      m.bodies().push_back(b);
    }
    f.mocap.push_back(m);
    for (const std::string d : {"drone1", "drone2"}) {
      orcamesh_msgs::msg::Detections det;
      det.header().stamp(stamp(t));
      det.header().frame_id(d + "/camera");
      orcamesh_msgs::msg::TagDetection x;
      x.tag_id(d == "drone1" ? 4 : 0);
      x.distance_m(6.0 - 0.08 * k);
      x.center().x_px(320.5 + k);
      det.detections().push_back(x);
      f.detections.emplace_back(d, det);
      orcamesh_msgs::msg::RelativeStates rs;
      rs.header().stamp(stamp(t));
      rs.header().frame_id("world");
      orcamesh_msgs::msg::RelativeState s;
      s.other_drone(d == "drone1" ? "drone2" : "drone1");
      s.p_rel_world().x(d == "drone1" ? 6.0 - 0.08 * k : -6.0 + 0.08 * k);
      s.tracked(k % 3 != 0);
      rs.states().push_back(s);
      f.states.emplace_back(d, rs);
      geometry_msgs::msg::TwistStamped c;
      c.header().stamp(stamp(t));
      c.header().frame_id("world");
      c.twist().linear().x(d == "drone1" ? 0.8 : -0.8);
      c.twist().linear().y(0.01 * k);
      f.commands.emplace_back(d, c);
      orcamesh_msgs::msg::AvoidanceStatus st;
      st.header().stamp(stamp(t));
      st.header().frame_id("world");
      st.mode(0);
      st.mode_reason("orca");
      st.v_pref_world().x(d == "drone1" ? 0.8 : -0.8);
      orcamesh_msgs::msg::NeighbourConstraint n;
      n.other_drone(s.other_drone());
      n.u().y(0.02 * k);
      n.plane_normal().y(1.0);
      n.active(k > 5);
      st.neighbours().push_back(n);
      f.status.emplace_back(d, st);
    }
  }
  return f;
}

TEST(BagTopics, TheDefaultSelectionIsEveryTopicButImagesWithRos2NamesTypesAndTheWritersQos) {
  const auto t = select_bag_topics(default_bag_topics(), {"drone1"});
  std::vector<std::string> names;
  for (const auto& x : t) names.push_back(x.info.name + " " + x.info.type);
  EXPECT_EQ(names, (std::vector<std::string>{"/world/mocap orcamesh_msgs/msg/MocapFrame",
                                             "/drone1/detections orcamesh_msgs/msg/Detections",
                                             "/drone1/relative_states orcamesh_msgs/msg/RelativeStates",
                                             "/drone1/preferred_velocity geometry_msgs/msg/TwistStamped",
                                             "/drone1/cmd_velocity geometry_msgs/msg/TwistStamped",
                                             "/drone1/avoidance/status orcamesh_msgs/msg/AvoidanceStatus",
                                             "/drone1/odometry nav_msgs/msg/Odometry",
                                             "/drone1/camera/camera_info sensor_msgs/msg/CameraInfo"}));
  EXPECT_EQ(t[0].dds_topic, "rt/world/mocap");
  EXPECT_FALSE(t[6].info.qos.reliable);  // odometry: best effort, as its writer
  EXPECT_TRUE(t[7].info.qos.transient_local);  // camera_info: latched
  EXPECT_DOUBLE_EQ(t[4].info.qos.deadline_s, 0.1);
  EXPECT_EQ(select_bag_topics({"all"}, {"drone1", "drone2"}).size(), 1u + 2u * 8u);
  try {
    select_bag_topics({"cmd_vel"}, {"drone1"});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--bag-topics: 'cmd_vel'"), std::string::npos) << e.what();
  }
}

TEST(BagTopics, GivenEveryTopicTheLoggerCanBag_WhenBagged_ThenEachTypeHasOneRos2idlDefinitionWithItsHash) {
  const auto all = select_bag_topics({"all"}, {"drone1", "drone2"});
  const fs::path dir = scratch();
  {
    std::vector<bag::TopicInfo> infos;
    for (const auto& t : all) infos.push_back(t.info);
    bag::BagWriter bw((dir / "defs_bag").string(), infos, {}, bag_definitions(all));
    bw.close();
  }
  const bag::BagReader reader((dir / "defs_bag").string());
  std::set<std::string> types, defined;
  std::map<std::string, std::string> hash;
  for (const auto& t : all) types.insert(t.info.type);
  for (const bag::MessageDefinition& d : reader.message_definitions()) {
    EXPECT_TRUE(defined.insert(d.topic_type).second) << d.topic_type << " twice";
    hash[d.topic_type] = d.type_description_hash;
    EXPECT_EQ(d.encoding, "ros2idl") << d.topic_type;
    EXPECT_EQ(d.encoded_message_definition.rfind(std::string(80, '=') + "\nIDL: " + d.topic_type + "\n", 0), 0u)
        << d.topic_type;
    EXPECT_EQ(d.type_description_hash.rfind("RIHS01_", 0), 0u) << d.topic_type;
  }
  EXPECT_EQ(defined, types);
  EXPECT_EQ(types.size(), 8u);  // MocapFrame, Detections, RelativeStates, TwistStamped, AvoidanceStatus, Odometry, CameraInfo, Image
  for (const auto& t : reader.metadata().topics) {
    EXPECT_EQ(t.type_description_hash, hash[t.topic.type]) << t.topic.name;  // metadata.yaml's, per topic
  }
}

TEST(BagTopics, TheRunsMetadataGoesIntoCustomDataAndComesBackExactly) {
  Recording r = two_drones();
  r.meta.drones[0].second = geometry::Ellipsoid{0.123456789012345, 0.2};
  const Recording back = recording_of(bag_custom_data(r));
  EXPECT_EQ(back.drones, r.drones);
  EXPECT_EQ(back.meta.seed, 11u);
  EXPECT_EQ(back.meta.notes, "bag replay test");
  ASSERT_EQ(back.meta.drones.size(), 2u);
  EXPECT_EQ(back.meta.drones[0].second.radius_xy_m, 0.123456789012345);  // exact, not rounded
  EXPECT_EQ(back.tag_to_drone, r.tag_to_drone);
  auto broken = bag_custom_data(r);
  broken.erase("orcamesh.drones");
  EXPECT_THROW(recording_of(broken), std::invalid_argument);
}

TEST(BagReplay, GivenAFlightsSamplesInABag_WhenReplayed_ThenTheDatabaseHasTheSameRowsInTheSameOrder) {
  const fs::path dir = scratch();
  const Recording rec = two_drones();
  const Flight f = flight();
  const auto selected = select_bag_topics(default_bag_topics(), rec.drones);
  std::vector<bag::TopicInfo> infos;
  for (const auto& t : selected) infos.push_back(t.info);

  // Live: rows straight into a database, and each sample into the bag, as the readers do.
  {
    logdb::LogWriter live((dir / "live.db").string(), rec.meta);
    bag::BagWriter bw((dir / "run_bag").string(), infos, bag_custom_data(rec), bag_definitions(selected));
    BagSink sink(bw, selected);
    mesh::SampleMeta meta;
    for (std::size_t k = 0; k < f.mocap.size(); ++k) {
      meta.reception_time_s = 1000.0 + 0.05 * static_cast<double>(k) + 0.001;
      push_rows(live, f.mocap[k]);
      sink.record<orcamesh_msgs::msg::MocapFramePubSubType>("rt/world/mocap", f.mocap[k], meta);
      for (std::size_t i = 2 * k; i < 2 * k + 2; ++i) {
        const std::string& d = f.detections[i].first;
        push_rows(live, d, f.detections[i].second, rec.tag_to_drone);
        sink.record<orcamesh_msgs::msg::DetectionsPubSubType>(topics::name(d, topics::detections), f.detections[i].second, meta);
        push_rows(live, d, f.states[i].second);
        sink.record<orcamesh_msgs::msg::RelativeStatesPubSubType>(topics::name(d, topics::relative_states), f.states[i].second, meta);
        push_rows(live, d, logdb::VelocityRow::Kind::Command, f.commands[i].second);
        sink.record<geometry_msgs::msg::TwistStampedPubSubType>(topics::name(d, topics::cmd_velocity), f.commands[i].second, meta);
        push_rows(live, d, f.status[i].second);
        sink.record<orcamesh_msgs::msg::AvoidanceStatusPubSubType>(topics::name(d, topics::avoidance_status), f.status[i].second, meta);
      }
    }
    EXPECT_TRUE(bw.close().metadata_written);
    live.close();
  }
  // From the bag.
  const bag::BagReader reader((dir / "run_bag").string());
  EXPECT_EQ(reader.metadata().message_count, 20u * 9u);
  const Recording from_bag = recording_of(reader.metadata().custom_data);
  ReplayCounts c;
  {
    logdb::LogWriter replayed((dir / "replayed.db").string(), from_bag.meta);
    c = replay_bag(reader, from_bag, replayed);
    replayed.close();
  }
  EXPECT_EQ(c.messages, 180u);
  EXPECT_EQ(c.decoded, 180u);
  EXPECT_EQ(c.undecodable, 0u);
  EXPECT_EQ(c.unknown_topic, 0u);
  EXPECT_EQ(c.reencoded_differently, 0u);
  EXPECT_EQ(c.per_topic.at("/drone2/avoidance/status"), 20u);
  for (const char* table : {"drone", "mocap", "detection", "relative_state", "velocity", "avoidance", "correction"}) {
    const std::string live = dump((dir / "live.db").string(), table);
    EXPECT_FALSE(live.empty()) << table;
    EXPECT_EQ(dump((dir / "replayed.db").string(), table), live) << table;
  }
  // And the scoring reads the same record from both.
  const auto a = logdb::load_trial_record((dir / "live.db").string());
  const auto b = logdb::load_trial_record((dir / "replayed.db").string());
  ASSERT_EQ(a.drones.size(), b.drones.size());
  EXPECT_EQ(a.drones[1].corrections.size(), b.drones[1].corrections.size());
  EXPECT_EQ(a.seed, b.seed);
}

TEST(BagReplay, GivenAMessageThatIsNotItsTopicsType_WhenReplayed_ThenItIsCountedUndecodableAndWritesNoRow) {
  const fs::path dir = scratch();
  const Recording rec = two_drones();
  const auto selected = select_bag_topics({"cmd_velocity"}, {"drone1"});
  {
    bag::BagWriter bw((dir / "bad_bag").string(), {selected[0].info}, bag_custom_data(rec), bag_definitions(selected));
    bw.write(0, 1, {0x00, 0x01, 0x00, 0x00, 0x01});  // a header and one byte: no TwistStamped
    bw.close();
  }
  const bag::BagReader reader((dir / "bad_bag").string());
  logdb::LogWriter log((dir / "bad.db").string(), rec.meta);
  const ReplayCounts c = replay_bag(reader, rec, log);
  log.close();
  EXPECT_EQ(c.messages, 1u);
  EXPECT_EQ(c.undecodable, 1u);
  EXPECT_EQ(c.decoded, 0u);
  EXPECT_EQ(dump((dir / "bad.db").string(), "velocity"), "");
}

}  // namespace
}  // namespace orcamesh::groundtruth_logger
