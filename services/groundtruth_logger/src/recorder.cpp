#include "orcamesh/groundtruth_logger/recorder.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "orcamesh/groundtruth_logger/rows.hpp"
#include "orcamesh/node/timing.hpp"

namespace orcamesh::groundtruth_logger {

namespace logdb = scoring::logdb;
namespace {

// Events of one reader -> event rows.
mesh::EndpointEvents events_for(logdb::LogWriter& log, const std::string& drone, const std::string& topic) {
  mesh::EndpointEvents ev;
  ev.on_deadline_missed = [&log, drone, topic](const mesh::DeadlineMissed& d) {
    log.push(logdb::EventRow{mesh::wall_now_s(), drone, topic, "deadline_missed",
                             "total " + std::to_string(d.total_count)});
  };
  ev.on_liveliness_changed = [&log, drone, topic](const mesh::LivelinessChanged& l) {
    log.push(logdb::EventRow{mesh::wall_now_s(), drone, topic, "liveliness_changed",
                             "alive " + std::to_string(l.alive_count) + " not_alive " +
                                 std::to_string(l.not_alive_count)});
  };
  ev.on_matched = [&log, drone, topic](const mesh::MatchChanged& m) {
    log.push(logdb::EventRow{mesh::wall_now_s(), drone, topic, "matched", "writers " + std::to_string(m.current_count)});
  };
  return ev;
}

// Refuses (counts) a sample stamped further ahead of the wall clock than any drone service
// admits: a far-future row would stretch the run's time axis and its scoring. No age bound: a
// simulator below real time stamps behind the wall clock, and every row of it is kept.
template <class Msg>
std::function<std::optional<std::string>(const Msg&)> stamp_guard() {
  return mesh::stamp_guard<Msg>(node::timing::kMaxStampAhead_s);
}

// A reader of a topic only the bag wants (odometry, camera): every sample into the bag.
template <class PubSubType>
mesh::Reader<PubSubType> bag_only_reader(mesh::Participant& participant, BagSink& bag, const std::string& drone,
                                         std::string_view topic, mesh::QosKind kind) {
  using Msg = typename PubSubType::type;
  const std::string dds_topic = mesh::topics::name(drone, topic);
  mesh::ReaderHandlers<Msg> h;
  h.on_sample = [&bag, dds_topic](const Msg& m, const mesh::SampleMeta& meta) {
    bag.record<PubSubType>(dds_topic, m, meta);
  };
  h.validate = stamp_guard<Msg>();
  return participant.make_reader<PubSubType>(topic, kind, std::move(h), {}, drone);
}

}  // namespace

struct Recorder::Readers {
  mesh::Reader<orcamesh_msgs::msg::MocapFramePubSubType> mocap;
  std::vector<mesh::Reader<orcamesh_msgs::msg::DetectionsPubSubType>> detections;
  std::vector<mesh::Reader<orcamesh_msgs::msg::RelativeStatesPubSubType>> relative_states;
  std::vector<mesh::Reader<geometry_msgs::msg::TwistStampedPubSubType>> velocities;
  std::vector<mesh::Reader<orcamesh_msgs::msg::AvoidanceStatusPubSubType>> status;
  // Only for the bag.
  std::vector<mesh::Reader<nav_msgs::msg::OdometryPubSubType>> odometry;
  std::vector<mesh::Reader<sensor_msgs::msg::CameraInfoPubSubType>> camera_info;
  std::vector<mesh::Reader<sensor_msgs::msg::ImagePubSubType>> images;
};

namespace {
// Rows of a sample into the log and, when the bag holds its topic, the sample into the bag.
template <class PubSubType, class Rows>
std::function<void(const typename PubSubType::type&, const mesh::SampleMeta&)> record_into(BagSink* bag,
                                                                                           std::string dds_topic,
                                                                                           Rows rows) {
  return [bag, dds_topic = std::move(dds_topic), rows](const typename PubSubType::type& m, const mesh::SampleMeta& meta) {
    rows(m);
    if (bag != nullptr) bag->record<PubSubType>(dds_topic, m, meta);
  };
}
}  // namespace

Recorder::Recorder(mesh::Participant& participant, logdb::LogWriter& log, const Recording& recording, BagSink* bag)
    : readers_(std::make_unique<Readers>()) {
  Readers& r = *readers_;
  mesh::EndpointOptions control_opt;
  control_opt.deadline_s = 0.5;  // >= every writer's offer; a miss means a service stalled
  namespace topics = mesh::topics;
  using orcamesh_msgs::msg::AvoidanceStatusPubSubType;
  using orcamesh_msgs::msg::DetectionsPubSubType;
  using orcamesh_msgs::msg::MocapFramePubSubType;
  using orcamesh_msgs::msg::RelativeStatesPubSubType;
  using geometry_msgs::msg::TwistStampedPubSubType;

  mesh::ReaderHandlers<orcamesh_msgs::msg::MocapFrame> mocap_h;
  mocap_h.on_sample = record_into<MocapFramePubSubType>(bag, topics::name(topics::world, topics::mocap),
                                                        [&log](const auto& f) { push_rows(log, f); });
  mocap_h.events = events_for(log, "world", "mocap");
  mocap_h.validate = stamp_guard<orcamesh_msgs::msg::MocapFrame>();
  r.mocap = participant.make_reader<MocapFramePubSubType>(topics::mocap, mesh::QosKind::control, std::move(mocap_h),
                                                          control_opt, topics::world);

  const std::map<int, std::string>* tags = &recording.tag_to_drone;
  for (const std::string& d : recording.drones) {
    mesh::ReaderHandlers<orcamesh_msgs::msg::Detections> det_h;
    det_h.on_sample = record_into<DetectionsPubSubType>(bag, topics::name(d, topics::detections),
                                                        [&log, d, tags](const auto& m) { push_rows(log, d, m, *tags); });
    det_h.events = events_for(log, d, "detections");
    det_h.validate = stamp_guard<orcamesh_msgs::msg::Detections>();
    r.detections.push_back(participant.make_reader<DetectionsPubSubType>(topics::detections, mesh::QosKind::control,
                                                                         std::move(det_h), control_opt, d));

    mesh::ReaderHandlers<orcamesh_msgs::msg::RelativeStates> rel_h;
    rel_h.on_sample = record_into<RelativeStatesPubSubType>(bag, topics::name(d, topics::relative_states),
                                                            [&log, d](const auto& m) { push_rows(log, d, m); });
    rel_h.events = events_for(log, d, "relative_states");
    rel_h.validate = stamp_guard<orcamesh_msgs::msg::RelativeStates>();
    r.relative_states.push_back(participant.make_reader<RelativeStatesPubSubType>(
        topics::relative_states, mesh::QosKind::control, std::move(rel_h), control_opt, d));

    for (const auto kind : {logdb::VelocityRow::Kind::Preferred, logdb::VelocityRow::Kind::Command}) {
      const bool pref = kind == logdb::VelocityRow::Kind::Preferred;
      const std::string_view topic = pref ? topics::preferred_velocity : topics::cmd_velocity;
      mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> h;
      h.on_sample = record_into<TwistStampedPubSubType>(bag, topics::name(d, topic),
                                                        [&log, d, kind](const auto& m) { push_rows(log, d, kind, m); });
      h.events = events_for(log, d, std::string(topic));
      h.validate = stamp_guard<geometry_msgs::msg::TwistStamped>();
      if (!pref) {
        // A command whose yaw rate the simulator would refuse is refused (counted) here too,
        // never written in part (rows.hpp's command_refusal; push_rows skips it as well).
        h.validate = [guard = std::move(h.validate)](const geometry_msgs::msg::TwistStamped& m) {
          if (auto why = guard(m)) return why;
          return command_refusal(m);
        };
      }
      // The preferred velocity is user input (QosKind::input): no deadline, so that a ROS 2
      // writer with default QoS is recorded too.
      r.velocities.push_back(participant.make_reader<TwistStampedPubSubType>(
          topic, pref ? mesh::QosKind::input : mesh::QosKind::control, std::move(h),
          pref ? mesh::EndpointOptions{} : control_opt, d));
    }

    mesh::ReaderHandlers<orcamesh_msgs::msg::AvoidanceStatus> st_h;
    st_h.on_sample = record_into<AvoidanceStatusPubSubType>(bag, topics::name(d, topics::avoidance_status),
                                                            [&log, d](const auto& s) { push_rows(log, d, s); });
    st_h.events = events_for(log, d, "avoidance/status");
    st_h.validate = stamp_guard<orcamesh_msgs::msg::AvoidanceStatus>();
    r.status.push_back(participant.make_reader<AvoidanceStatusPubSubType>(topics::avoidance_status,
                                                                          mesh::QosKind::status, std::move(st_h), {}, d));

    if (bag == nullptr) continue;
    if (bag->has(topics::name(d, topics::odometry))) {
      r.odometry.push_back(
          bag_only_reader<nav_msgs::msg::OdometryPubSubType>(participant, *bag, d, topics::odometry, mesh::QosKind::sensor));
    }
    // Every camera of the rig (camera 0 alone without one), on the simulator's topics.
    const std::size_t cameras = std::max<std::size_t>(1, recording.rig_cameras.size());
    for (std::size_t c = 0; c < cameras; ++c) {
      const std::string camera = c < recording.rig_cameras.size() ? recording.rig_cameras[c] : std::string();
      const std::string info_topic = topics::rig_camera_info(c, camera);
      const std::string image_topic = topics::rig_camera_image(c, camera);
      if (bag->has(topics::name(d, info_topic))) {
        r.camera_info.push_back(bag_only_reader<sensor_msgs::msg::CameraInfoPubSubType>(participant, *bag, d, info_topic,
                                                                                        mesh::QosKind::status));
      }
      if (bag->has(topics::name(d, image_topic))) {
        r.images.push_back(bag_only_reader<sensor_msgs::msg::ImagePubSubType>(participant, *bag, d, image_topic,
                                                                              mesh::QosKind::sensor));
      }
    }
  }
}

std::uint64_t Recorder::rejected_samples() const {
  std::vector<mesh::EndpointStats> e{readers_->mocap.stats()};
  for (const auto& r : readers_->detections) e.push_back(r.stats());
  for (const auto& r : readers_->relative_states) e.push_back(r.stats());
  for (const auto& r : readers_->velocities) e.push_back(r.stats());
  for (const auto& r : readers_->status) e.push_back(r.stats());
  return mesh::rejected_samples(e);
}

Recorder::~Recorder() {
  // In the order the shell used to close them; each Reader's destructor waits for a callback
  // in progress.
  readers_->images.clear();
  readers_->camera_info.clear();
  readers_->odometry.clear();
  readers_->status.clear();
  readers_->velocities.clear();
  readers_->relative_states.clear();
  readers_->detections.clear();
  readers_->mocap = {};
}

}  // namespace orcamesh::groundtruth_logger
