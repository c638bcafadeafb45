#pragma once
// The logger's ROS 2 bag (orcamesh::bag, rosbag2's sqlite3 format): which topics it can hold,
// the run's metadata carried in the bag's custom_data, and the sink its readers write to.
//
// Topics (relative names, per recorded drone D unless world): mocap (rt/world/mocap),
// detections, relative_states, preferred_velocity, cmd_velocity, avoidance/status, odometry,
// camera/camera_info, camera/image. Default: all but camera/image (230 KB a frame, 30 Hz per
// drone: about 7 MB/s each); "all" adds it. With a camera rig (Recording::rig_cameras),
// camera/camera_info and camera/image stand for every camera of the rig: camera 0's topics
// as above, and camera/<name>/camera_info, camera/<name>/image for each camera k >= 1 (the
// simulator's and the detector's names, mesh::topics::rig_camera_image), with the same types
// and QoS as camera 0's. In the bag a topic is its ROS 2 name
// (/drone1/cmd_velocity, /world/mocap), its ROS 2 type (geometry_msgs/msg/TwistStamped) and the
// QoS its writers offer (deploy/qos/README.md), each message the sample's CDR as received,
// stamped with its reception time.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "orcamesh/bag/writer.hpp"
#include "orcamesh/groundtruth_logger/recording.hpp"
#include "orcamesh/mesh/cdr.hpp"
#include "orcamesh/mesh/events.hpp"
#include "orcamesh/mesh/participant.hpp"

namespace orcamesh::groundtruth_logger {

/// The default of --bag-topics.
inline constexpr const char* kDefaultBagTopics =
    "mocap,detections,relative_states,preferred_velocity,cmd_velocity,avoidance/status,odometry,camera/camera_info";

/// kDefaultBagTopics as a list.
std::vector<std::string> default_bag_topics();

struct BagTopic {
  std::string dds_topic;  ///< "rt/drone1/cmd_velocity"
  std::string relative;   ///< "cmd_velocity"
  std::string ns;         ///< "drone1", or "world" for mocap
  bag::TopicInfo info;    ///< ROS 2 name, type, offered QoS
};

/// The topics of `names` ("all" = every topic above) for `drones`, in the order above, world
/// first; a drone's camera/camera_info and camera/image are each followed by the same topic of
/// every camera k >= 1 of `rig_cameras` (the rig's camera names in rig order; empty: no rig,
/// camera 0 only). Throws std::invalid_argument naming --bag-topics and the unknown name.
std::vector<BagTopic> select_bag_topics(const std::vector<std::string>& names, const std::vector<std::string>& drones,
                                        const std::vector<std::string>& rig_cameras = {});

/// One message definition per type of `topics` (once each), for the bag's message_definitions:
/// the type's ros2idl definition and RIHS01 hash from idl/ (orcamesh::msg_definitions), so
/// that a reader decodes the bag without knowing orcamesh_msgs. Throws std::logic_error naming
/// a type idl/ does not define.
std::vector<bag::MessageDefinition> bag_definitions(const std::vector<BagTopic>& topics);

/// The run's metadata as the bag's custom_data (orcamesh.scenario, orcamesh.seed, orcamesh.notes,
/// orcamesh.drones "name radius_xy_m half_height_m ...", orcamesh.tags "id drone ...", and with
/// a rig only orcamesh.rig "camera0 camera1 ..."), and back (no orcamesh.rig: no rig, as in a
/// bag written before rigs). recording_of throws std::invalid_argument naming the key that is
/// missing or malformed (a rig's camera names as world::validate_rig checks them).
std::map<std::string, std::string> bag_custom_data(const Recording& r);
Recording recording_of(const std::map<std::string, std::string>& custom_data);

/// Where the logger's readers put each sample of a selected topic. Thread-safe (the writer is).
class BagSink {
 public:
  /// `writer` must outlive this and hold `topics` in this order.
  BagSink(bag::BagWriter& writer, const std::vector<BagTopic>& topics);
  bool has(const std::string& dds_topic) const { return index_.count(dds_topic) > 0; }
  /// Queues the sample's CDR when `dds_topic` is in the bag (else nothing).
  template <class PubSubType>
  void record(const std::string& dds_topic, const typename PubSubType::type& sample, const mesh::SampleMeta& meta) {
    const auto it = index_.find(dds_topic);
    if (it == index_.end()) return;
    writer_.write(it->second, reception_ns(meta), mesh::to_cdr<PubSubType>(sample));
  }

 private:
  static std::int64_t reception_ns(const mesh::SampleMeta& meta);
  bag::BagWriter& writer_;
  std::map<std::string, std::size_t> index_;
};

}  // namespace orcamesh::groundtruth_logger
