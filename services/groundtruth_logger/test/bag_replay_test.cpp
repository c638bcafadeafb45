// The logger's ROS 2 bag, without DDS: samples put into a bag through BagSink (as the readers
// do) and replayed (bag_replay.hpp) give the same rows, in the same order, as the same samples
// pushed straight into a database (rows.hpp, as the live logger does); the bag's topics, names,
// types and run metadata, a camera rig's topics included; every message decodes and encodes
// again to its bytes; a command's yaw rate in its row, and a bad one refused.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "orcamesh/avoidance/gaze.hpp"
#include "orcamesh/bag/reader.hpp"
#include "orcamesh/groundtruth_logger/bag_replay.hpp"
#include "orcamesh/groundtruth_logger/bag_topics.hpp"
#include "orcamesh/groundtruth_logger/rows.hpp"
#include "orcamesh/mesh/topics.hpp"
#include "orcamesh/testing/scratch_dir.hpp"

namespace orcamesh::groundtruth_logger {
namespace {

namespace fs = std::filesystem;
namespace logdb = scoring::logdb;
namespace topics = mesh::topics;

fs::path scratch() {
  // One folder per process, removed at exit, emptied by each test.
  static const orcamesh::testing::ScratchDir folder("orcamesh_bag_replay_test");
  const fs::path& d = folder.path();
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

// One column of a query's rows, in their order (NaN for NULL).
std::vector<double> column(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr);
  std::vector<double> out;
  while (sqlite3_step(s) == SQLITE_ROW) {
    out.push_back(sqlite3_column_type(s, 0) == SQLITE_NULL ? std::nan("") : sqlite3_column_double(s, 0));
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return out;
}

// A command of `vx` (m/s) and the yaw rate `yaw_rate` (twist.angular.z, rad/s), stamped t.
geometry_msgs::msg::TwistStamped command(double t, double vx, double yaw_rate) {
  geometry_msgs::msg::TwistStamped c;
  c.header().stamp(stamp(t));
  c.header().frame_id("world");
  c.twist().linear().x(vx);
  c.twist().angular().z(yaw_rate);
  return c;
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
      // drone1 turns (active yaw), drone2 commands no yaw rate.
      geometry_msgs::msg::TwistStamped c = command(t, d == "drone1" ? 0.8 : -0.8, d == "drone1" ? 0.05 * k : 0.0);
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

// "name type" of each topic, in order.
std::vector<std::string> names_and_types(const std::vector<BagTopic>& selected) {
  std::vector<std::string> out;
  for (const auto& x : selected) out.push_back(x.info.name + " " + x.info.type);
  return out;
}

// The default selection for drone1 alone, as names_and_types() gives it.
std::vector<std::string> drone1_default_topics() {
  return {"/world/mocap orcamesh_msgs/msg/MocapFrame",
          "/drone1/detections orcamesh_msgs/msg/Detections",
          "/drone1/relative_states orcamesh_msgs/msg/RelativeStates",
          "/drone1/preferred_velocity geometry_msgs/msg/TwistStamped",
          "/drone1/cmd_velocity geometry_msgs/msg/TwistStamped",
          "/drone1/avoidance/status orcamesh_msgs/msg/AvoidanceStatus",
          "/drone1/odometry nav_msgs/msg/Odometry",
          "/drone1/camera/camera_info sensor_msgs/msg/CameraInfo"};
}

TEST(BagTopics, TheDefaultSelectionIsEveryTopicButImagesWithRos2NamesTypesAndTheWritersQos) {
  const auto t = select_bag_topics(default_bag_topics(), {"drone1"});
  EXPECT_EQ(names_and_types(t), drone1_default_topics());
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

// Every field of two offered QoS.
void expect_same_qos(const bag::OfferedQos& a, const bag::OfferedQos& b, const std::string& what) {
  EXPECT_EQ(a.reliable, b.reliable) << what;
  EXPECT_EQ(a.transient_local, b.transient_local) << what;
  EXPECT_EQ(a.depth, b.depth) << what;
  EXPECT_EQ(a.deadline_s, b.deadline_s) << what;
  EXPECT_EQ(a.lifespan_s, b.lifespan_s) << what;
  EXPECT_EQ(a.manual_by_topic, b.manual_by_topic) << what;
  EXPECT_EQ(a.liveliness_lease_s, b.liveliness_lease_s) << what;
}

TEST(BagTopics, GivenARig_ThenEveryCameraButTheFirstAddsItsOwnCameraTopicsWithCamera0sTypeAndQos) {
  const std::vector<std::string> rig = {"front", "left", "right"};
  const auto t = select_bag_topics(default_bag_topics(), {"drone1"}, rig);
  std::vector<std::string> expected = drone1_default_topics();
  expected.push_back("/drone1/camera/left/camera_info sensor_msgs/msg/CameraInfo");
  expected.push_back("/drone1/camera/right/camera_info sensor_msgs/msg/CameraInfo");
  EXPECT_EQ(names_and_types(t), expected);
  ASSERT_EQ(t.size(), 10u);
  // The simulator's and the detector's DDS names (mesh::topics::rig_camera_info).
  EXPECT_EQ(t[8].dds_topic, "rt/drone1/camera/left/camera_info");
  EXPECT_EQ(t[8].dds_topic, topics::name("drone1", topics::rig_camera_info(1, "left")));
  EXPECT_EQ(t[9].relative, "camera/right/camera_info");
  EXPECT_EQ(t[9].ns, "drone1");
  expect_same_qos(t[8].info.qos, t[7].info.qos, "left camera_info");  // latched, as camera 0's
  expect_same_qos(t[9].info.qos, t[7].info.qos, "right camera_info");

  // "all": every camera's image too, best effort as camera 0's; per drone 8 topics + 2 per camera.
  const auto all = select_bag_topics({"all"}, {"drone1", "drone2"}, rig);
  EXPECT_EQ(all.size(), 1u + 2u * (8u + 2u * 2u));
  std::map<std::string, BagTopic> by_name;
  for (const auto& x : all) EXPECT_TRUE(by_name.emplace(x.info.name, x).second) << x.info.name << " twice";
  for (const std::string d : {"drone1", "drone2"}) {
    const BagTopic& image0 = by_name.at("/" + d + "/camera/image");
    for (const std::string cam : {"left", "right"}) {
      const std::string name = "/" + d + "/camera/" + cam + "/image";
      ASSERT_TRUE(by_name.count(name)) << name;
      const BagTopic& image = by_name.at(name);
      EXPECT_EQ(image.info.type, "sensor_msgs/msg/Image") << name;
      EXPECT_EQ(image.dds_topic, "rt" + name) << name;
      EXPECT_FALSE(image.info.qos.reliable) << name;
      expect_same_qos(image.info.qos, image0.info.qos, name);
      EXPECT_EQ(by_name.at("/" + d + "/camera/" + cam + "/camera_info").info.type, "sensor_msgs/msg/CameraInfo");
    }
  }
  // Without a rig, and with a rig of one camera (camera 0 alone): exactly the topics of before.
  const auto names_of = [](const std::vector<BagTopic>& v) {
    std::vector<std::string> n;
    for (const auto& x : v) n.push_back(x.info.name);
    return n;
  };
  EXPECT_EQ(select_bag_topics({"all"}, {"drone1"}).size(), 1u + 8u);
  EXPECT_EQ(names_of(select_bag_topics({"all"}, {"drone1"}, {"front"})), names_of(select_bag_topics({"all"}, {"drone1"})));
  // Topics other than the cameras' are not multiplied by the rig.
  EXPECT_EQ(select_bag_topics({"cmd_velocity"}, {"drone1"}, rig).size(), 1u);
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
  // No rig: no orcamesh.rig (the custom_data of before), and none back.
  EXPECT_EQ(bag_custom_data(r).count("orcamesh.rig"), 0u);
  EXPECT_TRUE(back.rig_cameras.empty());
}

TEST(BagTopics, GivenARig_ThenItsCameraNamesGoIntoCustomDataAndComeBack_AndABadNameIsNamed) {
  Recording r = two_drones();
  r.rig_cameras = {"front", "left", "right"};
  const auto custom = bag_custom_data(r);
  EXPECT_EQ(custom.at("orcamesh.rig"), "front left right");
  EXPECT_EQ(recording_of(custom).rig_cameras, r.rig_cameras);
  for (const std::string bad : {"front Left", "front left left", "", "front ../x"}) {
    auto c = custom;
    c["orcamesh.rig"] = bad;
    try {
      recording_of(c);
      FAIL() << "no throw for orcamesh.rig '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("orcamesh.rig '" + bad + "'"), std::string::npos) << e.what();
    }
  }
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
  // Each command's yaw rate is in its row: drone1's 0.05 k rad/s, drone2's 0.
  const auto yaw1 = column((dir / "replayed.db").string(),
                           "SELECT yaw_rate_radps FROM velocity WHERE drone='drone1' AND kind='command' ORDER BY rowid");
  ASSERT_EQ(yaw1.size(), 20u);
  for (std::size_t k = 0; k < yaw1.size(); ++k) EXPECT_DOUBLE_EQ(yaw1[k], 0.05 * static_cast<double>(k)) << k;
  EXPECT_EQ(column((dir / "live.db").string(), "SELECT yaw_rate_radps FROM velocity WHERE drone='drone2'"),
            std::vector<double>(20, 0.0));
  EXPECT_EQ(c.refused, 0u);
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

// A camera's samples of drone `d`: a 4x2 mono8 image and its camera_info, stamped t.
sensor_msgs::msg::Image small_image(const std::string& d, double t) {
  sensor_msgs::msg::Image m;
  m.header().stamp(stamp(t));
  m.header().frame_id(d + "/camera_optical");
  m.width(4);
  m.height(2);
  m.encoding("mono8");
  m.step(4);
  m.data(std::vector<std::uint8_t>(8, 128));
  return m;
}
sensor_msgs::msg::CameraInfo small_info(const std::string& d, double t) {
  sensor_msgs::msg::CameraInfo m;
  m.header().stamp(stamp(t));
  m.header().frame_id(d + "/camera_optical");
  m.width(4);
  m.height(2);
  m.k()[0] = m.k()[4] = 3.0;
  return m;
}

TEST(BagReplay, GivenARigsCameraTopicsInABag_WhenReplayed_ThenEachIsDecodedAndCountedPerTopicAndOthersAreUnknown) {
  const fs::path dir = scratch();
  Recording rec = two_drones();
  rec.rig_cameras = {"front", "left", "right"};
  const auto selected = select_bag_topics({"camera/camera_info", "camera/image"}, rec.drones, rec.rig_cameras);
  ASSERT_EQ(selected.size(), 2u * 6u);
  std::vector<bag::TopicInfo> infos;
  for (const auto& t : selected) infos.push_back(t.info);
  // A camera the rig does not have, bagged by someone else.
  infos.push_back({"/drone1/camera/back/camera_info", "sensor_msgs/msg/CameraInfo", {}});
  {
    bag::BagWriter bw((dir / "rig_bag").string(), infos, bag_custom_data(rec), bag_definitions(selected));
    BagSink sink(bw, selected);
    mesh::SampleMeta meta;
    for (int k = 0; k < 5; ++k) {
      const double t = 1000.0 + 0.1 * k;
      meta.reception_time_s = t + 0.001;
      for (std::size_t c = 0; c < rec.rig_cameras.size(); ++c) {
        const std::string& cam = rec.rig_cameras[c];
        sink.record<sensor_msgs::msg::CameraInfoPubSubType>(topics::name("drone1", topics::rig_camera_info(c, cam)),
                                                            small_info("drone1", t), meta);
        sink.record<sensor_msgs::msg::ImagePubSubType>(topics::name("drone1", topics::rig_camera_image(c, cam)),
                                                       small_image("drone1", t), meta);
      }
      if (k < 2) {
        sink.record<sensor_msgs::msg::CameraInfoPubSubType>(topics::name("drone2", topics::rig_camera_info(1, "left")),
                                                            small_info("drone2", t), meta);
      }
      if (k < 3) {
        bw.write(infos.size() - 1, static_cast<std::int64_t>(t * 1e9),
                 mesh::to_cdr<sensor_msgs::msg::CameraInfoPubSubType>(small_info("drone1", t)));
      }
    }
    EXPECT_TRUE(bw.close().metadata_written);
  }
  const bag::BagReader reader((dir / "rig_bag").string());
  EXPECT_EQ(reader.metadata().message_count, 5u * 6u + 2u + 3u);
  const Recording from_bag = recording_of(reader.metadata().custom_data);
  ASSERT_EQ(from_bag.rig_cameras, rec.rig_cameras);
  ReplayCounts c;
  {
    logdb::LogWriter log((dir / "rig.db").string(), from_bag.meta);
    c = replay_bag(reader, from_bag, log);
    log.close();
  }
  EXPECT_EQ(c.messages, 35u);
  EXPECT_EQ(c.decoded, 32u);
  EXPECT_EQ(c.undecodable, 0u);
  EXPECT_EQ(c.unknown_topic, 3u);  // the back camera's
  EXPECT_EQ(c.reencoded_differently, 0u);
  for (const std::string cam : {"", "left/", "right/"}) {
    EXPECT_EQ(c.per_topic["/drone1/camera/" + cam + "image"], 5u) << cam;
    EXPECT_EQ(c.per_topic["/drone1/camera/" + cam + "camera_info"], 5u) << cam;
  }
  EXPECT_EQ(c.per_topic["/drone2/camera/left/camera_info"], 2u);
  EXPECT_EQ(c.per_topic.count("/drone1/camera/back/camera_info"), 0u);

  // Replayed for a recording without the rig: only camera 0's topics are the logger's.
  Recording no_rig = from_bag;
  no_rig.rig_cameras.clear();
  logdb::LogWriter log((dir / "no_rig.db").string(), no_rig.meta);
  const ReplayCounts n = replay_bag(reader, no_rig, log);
  log.close();
  EXPECT_EQ(n.decoded, 10u);
  EXPECT_EQ(n.unknown_topic, 25u);
}

TEST(BagReplay, GivenCommandsWithYawRates_ThenEachRowKeepsItsYawRate_AndABadOneIsRefusedCountedAndWritesNoRow) {
  const fs::path dir = scratch();
  const Recording rec = two_drones();
  const double nan = std::nan("");
  const double max = orcamesh::avoidance::kMaxYawRateCommand_radps;
  geometry_msgs::msg::TwistStamped tilted = command(1000.3, 0.5, 0.1);
  tilted.twist().angular().x(0.2);  // not a yaw rate: not this wire's convention
  // Good, bad, good, bad, bad, good.
  const std::vector<geometry_msgs::msg::TwistStamped> commands = {
      command(1000.0, 0.5, 0.7), command(1000.1, 0.5, nan),  command(1000.2, 0.5, -max),
      tilted,                    command(1000.4, 0.5, std::nextafter(max, 1e300)), command(1000.5, 0.5, 0.0)};
  const std::vector<bool> good = {true, false, true, false, false, true};
  for (std::size_t i = 0; i < commands.size(); ++i) {
    EXPECT_EQ(!command_refusal(commands[i]).has_value(), good[i]) << i;
  }
  EXPECT_NE(command_refusal(commands[1])->find("angular.z"), std::string::npos) << *command_refusal(commands[1]);

  const auto selected = select_bag_topics({"preferred_velocity", "cmd_velocity"}, {"drone1"});
  std::vector<bag::TopicInfo> infos;
  for (const auto& t : selected) infos.push_back(t.info);
  {
    logdb::LogWriter live((dir / "live.db").string(), rec.meta);
    bag::BagWriter bw((dir / "yaw_bag").string(), infos, bag_custom_data(rec), bag_definitions(selected));
    BagSink sink(bw, selected);
    mesh::SampleMeta meta;
    meta.reception_time_s = 1001.0;
    // A preferred velocity's angular part is not a command's yaw rate: its row says 0.
    const auto pref = command(999.9, 0.5, 0.3);
    EXPECT_TRUE(push_rows(live, "drone1", logdb::VelocityRow::Kind::Preferred, pref));
    sink.record<geometry_msgs::msg::TwistStampedPubSubType>("rt/drone1/preferred_velocity", pref, meta);
    for (std::size_t i = 0; i < commands.size(); ++i) {
      EXPECT_EQ(push_rows(live, "drone1", logdb::VelocityRow::Kind::Command, commands[i]), good[i]) << i;
      sink.record<geometry_msgs::msg::TwistStampedPubSubType>("rt/drone1/cmd_velocity", commands[i], meta);
    }
    EXPECT_TRUE(bw.close().metadata_written);
    const auto w = live.close();
    EXPECT_EQ(w.tables[3].accepted, 4u);  // velocity: the preferred row and the three good commands
  }
  EXPECT_EQ(column((dir / "live.db").string(), "SELECT yaw_rate_radps FROM velocity ORDER BY rowid"),
            (std::vector<double>{0.0, 0.7, -max, 0.0}));
  EXPECT_EQ(column((dir / "live.db").string(), "SELECT stamp_s FROM velocity WHERE kind='command' ORDER BY rowid"),
            (std::vector<double>{1000.0, 1000.2, 1000.5}));

  // The bag holds all seven; the replay refuses the same three and writes the same rows.
  const bag::BagReader reader((dir / "yaw_bag").string());
  ReplayCounts c;
  {
    logdb::LogWriter replayed((dir / "replayed.db").string(), rec.meta);
    c = replay_bag(reader, rec, replayed);
    replayed.close();
  }
  EXPECT_EQ(c.messages, 7u);
  EXPECT_EQ(c.decoded, 7u);
  EXPECT_EQ(c.refused, 3u);
  EXPECT_EQ(dump((dir / "replayed.db").string(), "velocity"), dump((dir / "live.db").string(), "velocity"));
}

}  // namespace
}  // namespace orcamesh::groundtruth_logger
