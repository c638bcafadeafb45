#include "orcamesh/groundtruth_logger/bag_replay.hpp"

#include <algorithm>
#include <functional>
#include <set>

#include "orcamesh/groundtruth_logger/rows.hpp"
#include "orcamesh/mesh/cdr.hpp"
#include "orcamesh/mesh/messages.hpp"
#include "orcamesh/mesh/topics.hpp"

namespace orcamesh::groundtruth_logger {

namespace logdb = scoring::logdb;
namespace topics = mesh::topics;

namespace {

// Decodes one message as PubSubType's type, checks that encoding it again gives the bag's bytes,
// then hands it to `rows`.
template <class PubSubType>
void decode(const bag::BagMessage& m, ReplayCounts& c, const std::function<void(const typename PubSubType::type&)>& rows) {
  typename PubSubType::type sample;
  if (!mesh::from_cdr<PubSubType>(m.data, sample)) {
    ++c.undecodable;
    return;
  }
  ++c.decoded;
  ++c.per_topic[m.topic->name];
  if (mesh::to_cdr<PubSubType>(sample) != m.data) ++c.reencoded_differently;
  if (rows) rows(sample);
}

}  // namespace

ReplayCounts replay_bag(const bag::BagReader& bag, const Recording& recording, logdb::LogWriter& log) {
  ReplayCounts c;
  const auto recorded = [&](const std::string& ns) {
    return std::find(recording.drones.begin(), recording.drones.end(), ns) != recording.drones.end();
  };
  // The rig's cameras k >= 1 (camera 0 is camera/image and camera/camera_info).
  std::set<std::string> rig_images, rig_infos;
  for (std::size_t k = 1; k < recording.rig_cameras.size(); ++k) {
    rig_images.insert(topics::rig_camera_image(k, recording.rig_cameras[k]));
    rig_infos.insert(topics::rig_camera_info(k, recording.rig_cameras[k]));
  }
  bag.for_each_message([&](const bag::BagMessage& m) {
    ++c.messages;
    std::string ns, topic;
    // The bag's name is the DDS name without "rt/" and with a leading '/'.
    if (m.topic->name.empty() || !topics::split("rt" + m.topic->name, ns, topic) ||
        (ns != topics::world && !recorded(ns))) {
      ++c.unknown_topic;
      return;
    }
    using logdb::VelocityRow;
    if (ns == topics::world && topic == topics::mocap) {
      decode<orcamesh_msgs::msg::MocapFramePubSubType>(m, c, [&](const auto& f) { push_rows(log, f); });
    } else if (topic == topics::detections) {
      decode<orcamesh_msgs::msg::DetectionsPubSubType>(
          m, c, [&](const auto& d) { push_rows(log, ns, d, recording.tag_to_drone); });
    } else if (topic == topics::relative_states) {
      decode<orcamesh_msgs::msg::RelativeStatesPubSubType>(m, c, [&](const auto& s) { push_rows(log, ns, s); });
    } else if (topic == topics::preferred_velocity || topic == topics::cmd_velocity) {
      const auto kind = topic == topics::preferred_velocity ? VelocityRow::Kind::Preferred : VelocityRow::Kind::Command;
      decode<geometry_msgs::msg::TwistStampedPubSubType>(m, c, [&](const auto& v) {
        if (!push_rows(log, ns, kind, v)) ++c.refused;
      });
    } else if (topic == topics::avoidance_status) {
      decode<orcamesh_msgs::msg::AvoidanceStatusPubSubType>(m, c, [&](const auto& s) { push_rows(log, ns, s); });
    } else if (topic == topics::odometry) {
      decode<nav_msgs::msg::OdometryPubSubType>(m, c, {});
    } else if (topic == topics::camera_info || rig_infos.count(topic)) {
      decode<sensor_msgs::msg::CameraInfoPubSubType>(m, c, {});
    } else if (topic == topics::camera_image || rig_images.count(topic)) {
      decode<sensor_msgs::msg::ImagePubSubType>(m, c, {});
    } else {
      ++c.unknown_topic;
    }
  });
  return c;
}

}  // namespace orcamesh::groundtruth_logger
