#include "orcamesh/groundtruth_logger/recorder.hpp"

#include <string>
#include <vector>

#include "orcamesh/node/timing.hpp"

namespace orcamesh::groundtruth_logger {

namespace logdb = scoring::logdb;
using geometry::Quat;
using geometry::Vec3;

namespace {

Vec3 vec(const geometry_msgs::msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 vec(const geometry_msgs::msg::Point& v) { return {v.x(), v.y(), v.z()}; }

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

}  // namespace

struct Recorder::Readers {
  mesh::Reader<orcamesh_msgs::msg::MocapFramePubSubType> mocap;
  std::vector<mesh::Reader<orcamesh_msgs::msg::DetectionsPubSubType>> detections;
  std::vector<mesh::Reader<orcamesh_msgs::msg::RelativeStatesPubSubType>> relative_states;
  std::vector<mesh::Reader<geometry_msgs::msg::TwistStampedPubSubType>> velocities;
  std::vector<mesh::Reader<orcamesh_msgs::msg::AvoidanceStatusPubSubType>> status;
};

Recorder::Recorder(mesh::Participant& participant, logdb::LogWriter& log, const Recording& recording)
    : readers_(std::make_unique<Readers>()) {
  Readers& r = *readers_;
  mesh::EndpointOptions control_opt;
  control_opt.deadline_s = 0.5;  // >= every writer's offer; a miss means a service stalled

  mesh::ReaderHandlers<orcamesh_msgs::msg::MocapFrame> mocap_h;
  mocap_h.on_sample = [&log](const orcamesh_msgs::msg::MocapFrame& f, const mesh::SampleMeta&) {
    const double t = mesh::to_seconds(f.header().stamp());
    for (const auto& b : f.bodies()) {
      const auto& q = b.pose_world_body().orientation();
      log.push(logdb::MocapRow{t, b.name(), vec(b.pose_world_body().position()), vec(b.v_world()),
                               Quat(q.w(), q.x(), q.y(), q.z())});
    }
  };
  mocap_h.events = events_for(log, "world", "mocap");
  mocap_h.validate = stamp_guard<orcamesh_msgs::msg::MocapFrame>();
  r.mocap = participant.make_reader<orcamesh_msgs::msg::MocapFramePubSubType>(
      mesh::topics::mocap, mesh::QosKind::control, std::move(mocap_h), control_opt, mesh::topics::world);

  const std::map<int, std::string>* tags = &recording.tag_to_drone;
  for (const std::string& d : recording.drones) {
    mesh::ReaderHandlers<orcamesh_msgs::msg::Detections> det_h;
    det_h.on_sample = [&log, d, tags](const orcamesh_msgs::msg::Detections& m, const mesh::SampleMeta&) {
      const double t = mesh::to_seconds(m.header().stamp());
      for (const auto& x : m.detections()) {
        // The detector names the drone (other_drone); older writers left it empty: then the map.
        log.push(logdb::DetectionRow{t, d, detection_target(x.other_drone(), x.tag_id(), *tags), x.tag_id(),
                                     x.center().x_px(), x.center().y_px(), x.distance_m(), x.decision_margin()});
      }
    };
    det_h.events = events_for(log, d, "detections");
    det_h.validate = stamp_guard<orcamesh_msgs::msg::Detections>();
    r.detections.push_back(participant.make_reader<orcamesh_msgs::msg::DetectionsPubSubType>(
        mesh::topics::detections, mesh::QosKind::control, std::move(det_h), control_opt, d));

    mesh::ReaderHandlers<orcamesh_msgs::msg::RelativeStates> rel_h;
    rel_h.on_sample = [&log, d](const orcamesh_msgs::msg::RelativeStates& m, const mesh::SampleMeta&) {
      const double t = mesh::to_seconds(m.header().stamp());
      for (const auto& s : m.states()) {
        log.push(logdb::RelativeStateRow{t, d, s.other_drone(), vec(s.p_rel_world()), vec(s.v_rel_world()),
                                         s.tracked(), s.age_s()});
      }
    };
    rel_h.events = events_for(log, d, "relative_states");
    rel_h.validate = stamp_guard<orcamesh_msgs::msg::RelativeStates>();
    r.relative_states.push_back(participant.make_reader<orcamesh_msgs::msg::RelativeStatesPubSubType>(
        mesh::topics::relative_states, mesh::QosKind::control, std::move(rel_h), control_opt, d));

    for (const auto kind : {logdb::VelocityRow::Kind::Preferred, logdb::VelocityRow::Kind::Command}) {
      const bool pref = kind == logdb::VelocityRow::Kind::Preferred;
      mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> h;
      h.on_sample = [&log, d, kind](const geometry_msgs::msg::TwistStamped& m, const mesh::SampleMeta&) {
        log.push(logdb::VelocityRow{mesh::to_seconds(m.header().stamp()), d, kind, vec(m.twist().linear())});
      };
      h.events = events_for(log, d, pref ? "preferred_velocity" : "cmd_velocity");
      h.validate = stamp_guard<geometry_msgs::msg::TwistStamped>();
      // The preferred velocity is user input (QosKind::input): no deadline, so that a ROS 2
      // writer with default QoS is recorded too.
      r.velocities.push_back(participant.make_reader<geometry_msgs::msg::TwistStampedPubSubType>(
          pref ? mesh::topics::preferred_velocity : mesh::topics::cmd_velocity,
          pref ? mesh::QosKind::input : mesh::QosKind::control, std::move(h),
          pref ? mesh::EndpointOptions{} : control_opt, d));
    }

    mesh::ReaderHandlers<orcamesh_msgs::msg::AvoidanceStatus> st_h;
    st_h.on_sample = [&log, d](const orcamesh_msgs::msg::AvoidanceStatus& s, const mesh::SampleMeta&) {
      const double t = mesh::to_seconds(s.header().stamp());
      const Vec3 pref = vec(s.v_pref_world());
      log.push(logdb::AvoidanceRow{t, d, s.mode(), s.mode_reason(), pref, vec(s.v_cmd_world()), s.feasible(),
                                   s.largest_violation_mps()});
      for (const auto& n : s.neighbours()) {
        log.push(logdb::correction_row(t, d, n.other_drone(), vec(n.u()), vec(n.plane_point()), vec(n.plane_normal()),
                                       n.active(), pref));
      }
    };
    st_h.events = events_for(log, d, "avoidance/status");
    st_h.validate = stamp_guard<orcamesh_msgs::msg::AvoidanceStatus>();
    r.status.push_back(participant.make_reader<orcamesh_msgs::msg::AvoidanceStatusPubSubType>(
        mesh::topics::avoidance_status, mesh::QosKind::status, std::move(st_h), {}, d));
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
  readers_->status.clear();
  readers_->velocities.clear();
  readers_->relative_states.clear();
  readers_->detections.clear();
  readers_->mocap = {};
}

}  // namespace orcamesh::groundtruth_logger
