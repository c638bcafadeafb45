#include "estimator_loop.hpp"

#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <variant>

#include <spdlog/spdlog.h>

#include "orcamesh/wire/wire.hpp"

namespace orcamesh::estimator_service {

namespace {
struct Wake {};
using Input = std::variant<orcamesh_msgs::msg::Detections, nav_msgs::msg::Odometry, geometry_msgs::msg::TwistStamped,
                           Wake>;
}  // namespace

void LoopCounters::add_to(node::CountersLine& line, std::size_t tracks_now) const {
  line.add("refused_decode", static_cast<double>(refused_decode)).add("written", static_cast<double>(written));
  line.add("write_failures", static_cast<double>(write_failures)).add("inbox_dropped", static_cast<double>(inbox_dropped));
  line.add("tracks_now", static_cast<double>(tracks_now));
  line.add("rejected_samples", static_cast<double>(rejected_samples));
}

LoopCounters run_estimator(node::EstimatorNode& est, mesh::Participant& participant, const std::string& drone,
                           const mesh::ShutdownSignal& stop) {
  auto writer = participant.make_writer<orcamesh_msgs::msg::RelativeStatesPubSubType>(mesh::topics::relative_states,
                                                                                    mesh::QosKind::control);
  mesh::BoundedQueue<Input> inbox(256);
  const node::timing::NodeTiming& timing = est.params().timing;
  auto det_r = mesh::make_inbox_reader<orcamesh_msgs::msg::DetectionsPubSubType>(
      participant, mesh::topics::detections, mesh::QosKind::control, inbox, timing.control_deadline_s, Wake{});
  auto odom_r = mesh::make_inbox_reader<nav_msgs::msg::OdometryPubSubType>(
      participant, mesh::topics::odometry, mesh::QosKind::sensor, inbox, timing.control_deadline_s, Wake{});
  auto cmd_r = mesh::make_inbox_reader<geometry_msgs::msg::TwistStampedPubSubType>(
      participant, mesh::topics::cmd_velocity, mesh::QosKind::control, inbox, timing.vehicle_command_timeout_s, Wake{});

  LoopCounters c;
  std::map<std::string, int> tag_of;  // the newest tag id seen of each drone (other_tag_id)
  while (!stop.requested()) {
    std::optional<Input> in = inbox.wait_take(std::chrono::milliseconds(50));
    const double t = mesh::wall_now_s();
    std::optional<node::EstimatorOutput> out;
    if (in) {
      if (const auto* d = std::get_if<orcamesh_msgs::msg::Detections>(&*in)) {
        if (auto s = wire::decode_detections(*d)) {
          for (const auto& det : s->frame.detections) if (!det.drone.empty()) tag_of[det.drone] = det.tag_id;
          out = est.on_detections(s->frame, t);
        } else {
          ++c.refused_decode;
        }
      } else if (const auto* o = std::get_if<nav_msgs::msg::Odometry>(&*in)) {
        if (auto s = wire::decode_odometry(*o)) out = est.on_odometry(*s, t); else ++c.refused_decode;
      } else if (const auto* m = std::get_if<geometry_msgs::msg::TwistStamped>(&*in)) {
        if (auto s = wire::decode_command(*m)) est.on_command(*s, t); else ++c.refused_decode;
      }
    }
    est.poll(t);
    if (out) (writer.write(wire::encode_relative_states(out->states, drone, tag_of)) ? c.written : c.write_failures) += 1;
    for (const node::EstimatorInputChange& ch : est.take_input_changes()) {
      if (ch.lost) spdlog::warn("estimator[{}]: {} lost{}", drone, to_string(ch.input),
                                ch.input == node::EstimatorInput::kOdometry ? ", withholding states" : ", tracks coast");
      else spdlog::info("estimator[{}]: {} back", drone, to_string(ch.input));
    }
  }
  inbox.close();
  c.inbox_dropped = inbox.dropped();
  c.rejected_samples = mesh::rejected_samples(participant.stats());
  return c;
}

void print_tracks(const node::EstimatorNode& est) {
  for (const auto& tr : est.estimator().snapshot().tracks) {
    std::printf("track %s p_rel=%.3f,%.3f,%.3f v_rel=%.3f,%.3f,%.3f tracked=%d age_s=%.3f\n", tr.drone.c_str(),
                tr.p_rel_world_m.x(), tr.p_rel_world_m.y(), tr.p_rel_world_m.z(), tr.v_rel_world_mps.x(),
                tr.v_rel_world_mps.y(), tr.v_rel_world_mps.z(), tr.status == estimation::TrackStatus::kTracked,
                tr.age_s);
  }
}

}  // namespace orcamesh::estimator_service
