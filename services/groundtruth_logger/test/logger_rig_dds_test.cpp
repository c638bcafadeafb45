// orcamesh_groundtruth_logger with a camera rig over real DDS (localhost mode, a domain of this
// test): with the scenario's rig (test/rig.yaml: front, left, right) and --bag-topics all, the
// bag holds every camera's camera_info and image, each under its own ROS 2 name
// (/drone1/camera/left/image, as the simulator and the detector name them) with camera 0's type
// and QoS; a peer plays drone1's three cameras, the logger bags what it receives of each, and
// the bag replayed (bag_replay.hpp) counts each camera's samples per topic.
#include <array>
#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "orcamesh/bag/reader.hpp"
#include "orcamesh/groundtruth_logger/bag_replay.hpp"
#include "orcamesh/groundtruth_logger/bag_topics.hpp"
#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/test_peer/hostile.hpp"
#include "orcamesh/test_peer/received.hpp"
#include "orcamesh/test_peer/service_process.hpp"
#include "orcamesh/test_peer/test_bed.hpp"

namespace mesh = orcamesh::mesh;
namespace peer = orcamesh::test_peer;
namespace gtl = orcamesh::groundtruth_logger;
namespace fs = std::filesystem;

namespace {

using ImageT = sensor_msgs::msg::ImagePubSubType;
using InfoT = sensor_msgs::msg::CameraInfoPubSubType;

const std::array<std::string, 3> kRig = {"front", "left", "right"};  // test/rig.yaml's

TEST(LoggerRigOverDds, GivenARigThenEveryCamerasTopicsAreBaggedWithCamera0sTypeAndQosAndTheReplayCountsEach) {
  const fs::path dir = fs::temp_directory_path() / ("logger_rig_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db = (dir / "run.db").string();
  std::optional<peer::TestBed> bed;
  bed.emplace(std::vector<std::string>{ORCAMESH_SERVICE_EXE, "--scenario", ORCAMESH_SCENARIO, "--db", db,
                                       "--bag-topics", "all"},
              ORCAMESH_QOS_FILE, "logger_rig_test_peer");
  std::vector<mesh::Writer<ImageT>> images;
  std::vector<mesh::Writer<InfoT>> infos;
  for (std::size_t c = 0; c < kRig.size(); ++c) {
    images.push_back(bed->peer().make_writer<ImageT>(mesh::topics::rig_camera_image(c, kRig[c]), mesh::QosKind::sensor));
    infos.push_back(bed->peer().make_writer<InfoT>(mesh::topics::rig_camera_info(c, kRig[c]), mesh::QosKind::status));
  }
  const auto all_matched = [&] {
    for (std::size_t c = 0; c < kRig.size(); ++c) {
      if (images[c].stats().matched < 1 || infos[c].stats().matched < 1) return false;
    }
    return true;
  };
  for (int i = 0; i < 200 && !all_matched(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(all_matched()) << "the logger has no reader of every rig camera's topics";
  {
    // Each camera at 30 Hz for 1.5 s; its camera_info once a second, as the simulator does.
    long tick = 0;
    peer::Ticker cameras(1.0 / 30.0, [&] {
      const double now = mesh::wall_now_s();
      for (std::size_t c = 0; c < kRig.size(); ++c) {
        images[c].write(peer::grey_image("drone1", now, 64, 36));
        if (tick % 30 == 0) infos[c].write(peer::camera_info("drone1", now));
      }
      ++tick;
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto stopped = bed->service().stop();
  EXPECT_TRUE(stopped.clean) << "the logger must exit cleanly on SIGTERM";
  bed.reset();

  const orcamesh::bag::BagReader reader((dir / "run_bag").string());
  std::map<std::string, orcamesh::bag::TopicInfo> topics;
  for (const auto& t : reader.topics()) topics[t.name] = t;
  std::map<std::string, std::uint64_t> counted;
  for (const auto& t : reader.metadata().topics) counted[t.topic.name] = t.message_count;
  for (const std::string d : {"drone1", "drone2"}) {
    const std::string info0 = "/" + d + "/camera/camera_info", image0 = "/" + d + "/camera/image";
    ASSERT_TRUE(topics.count(info0) && topics.count(image0)) << d;
    for (const std::string cam : {"left", "right"}) {
      const std::string info = "/" + d + "/camera/" + cam + "/camera_info", image = "/" + d + "/camera/" + cam + "/image";
      ASSERT_TRUE(topics.count(info)) << info;
      ASSERT_TRUE(topics.count(image)) << image;
      EXPECT_EQ(topics[info].type, "sensor_msgs/msg/CameraInfo") << info;
      EXPECT_EQ(topics[image].type, "sensor_msgs/msg/Image") << image;
      EXPECT_TRUE(topics[info].qos.reliable && topics[info].qos.transient_local) << info << ": latched, as camera 0's";
      EXPECT_EQ(topics[info].qos.transient_local, topics[info0].qos.transient_local) << info;
      EXPECT_FALSE(topics[image].qos.reliable) << image << ": best effort, as camera 0's";
      EXPECT_EQ(topics[image].qos.deadline_s, topics[image0].qos.deadline_s) << image;
      EXPECT_EQ(topics[image].qos.liveliness_lease_s, topics[image0].qos.liveliness_lease_s) << image;
    }
  }
  EXPECT_EQ(topics.size(), 1u + 2u * (8u + 2u * 2u)) << "a topic more or less than the rig's";
  // What the peer sent on drone1's cameras was received and bagged, camera by camera.
  for (std::size_t c = 0; c < kRig.size(); ++c) {
    const std::string base = c == 0 ? "/drone1/camera/" : "/drone1/camera/" + kRig[c] + "/";
    EXPECT_GE(counted[base + "image"], 10u) << base;
    EXPECT_GE(counted[base + "camera_info"], 1u) << base;
  }

  // The replay reads the rig back from the bag and decodes every camera's topics.
  const gtl::Recording rec = gtl::recording_of(reader.metadata().custom_data);
  EXPECT_EQ(rec.rig_cameras, (std::vector<std::string>(kRig.begin(), kRig.end())));
  gtl::ReplayCounts n;
  {
    orcamesh::scoring::logdb::LogWriter log((dir / "replayed.db").string(), rec.meta);
    n = gtl::replay_bag(reader, rec, log);
    log.close();
  }
  EXPECT_EQ(n.unknown_topic, 0u);
  EXPECT_EQ(n.undecodable, 0u);
  EXPECT_EQ(n.decoded, n.messages);
  for (std::size_t c = 0; c < kRig.size(); ++c) {
    const std::string base = c == 0 ? "/drone1/camera/" : "/drone1/camera/" + kRig[c] + "/";
    EXPECT_EQ(n.per_topic[base + "image"], counted[base + "image"]) << base;
    EXPECT_EQ(n.per_topic[base + "camera_info"], counted[base + "camera_info"]) << base;
  }
  fs::remove_all(dir);
}

}  // namespace
