#include "avoidance_loop.hpp"

#include <algorithm>
#include <chrono>
#include <optional>
#include <variant>

#include <spdlog/spdlog.h>

#include "orcamesh/wire/wire.hpp"

namespace orcamesh::avoidance_service {

namespace {
struct Wake {};
struct Preferred {
  Preferred(const geometry_msgs::msg::TwistStamped& t) : m(t) {}  // NOLINT: implicit, for the inbox
  geometry_msgs::msg::TwistStamped m;
};
using Input = std::variant<nav_msgs::msg::Odometry, Preferred, orcamesh_msgs::msg::RelativeStates, Wake>;
}  // namespace

void LoopCounters::add_to(node::CountersLine& line) const {
  line.add("refused_decode", static_cast<double>(refused_decode))
      .add("commands_written", static_cast<double>(commands_written));
  line.add("status_written", static_cast<double>(status_written))
      .add("write_failures", static_cast<double>(write_failures));
  line.add("inbox_dropped", static_cast<double>(inbox_dropped));
  line.add("rejected_samples", static_cast<double>(rejected_samples));
}

LoopCounters run_avoidance(node::AvoidanceNode& avoid, mesh::Participant& participant, const std::string& drone,
                           const mesh::ShutdownSignal& stop) {
  mesh::BoundedQueue<Input> inbox(256);
  const double deadline_s = avoid.params().timing.control_deadline_s;
  auto odom_r = mesh::make_inbox_reader<nav_msgs::msg::OdometryPubSubType>(
      participant, mesh::topics::odometry, mesh::QosKind::sensor, inbox, deadline_s, Wake{});
  // User input (a ROS 2 teleop node too): no DDS deadline, the node sees it stop on its clock.
  auto pref_r = mesh::make_inbox_reader<geometry_msgs::msg::TwistStampedPubSubType>(
      participant, mesh::topics::preferred_velocity, mesh::QosKind::input, inbox, /*deadline_s=*/0.0, Wake{});
  auto rel_r = mesh::make_inbox_reader<orcamesh_msgs::msg::RelativeStatesPubSubType>(
      participant, mesh::topics::relative_states, mesh::QosKind::control, inbox, deadline_s, Wake{});
  auto cmd_w = participant.make_writer<geometry_msgs::msg::TwistStampedPubSubType>(mesh::topics::cmd_velocity,
                                                                                   mesh::QosKind::control);
  auto status_w = participant.make_writer<orcamesh_msgs::msg::AvoidanceStatusPubSubType>(
      mesh::topics::avoidance_status, mesh::QosKind::status);

  LoopCounters c;
  avoidance::Mode mode = avoidance::Mode::kHoverNoPreferred;
  auto act = [&](const std::optional<node::AvoidanceOutput>& out) {
    if (!out) return;
    avoidance::Decision d = out->decision;
    d.stamp_s = out->stamp_s;  // stamped with its data's measurement time
    if (d.mode != mode) spdlog::info("avoidance[{}]: mode {} -> {}", drone, to_string(mode), to_string(d.mode));
    mode = d.mode;
    const auto cmd = wire::encode_velocity({d.stamp_s, d.cmd_velocity_mps}, out->yaw_rate_radps);
    (cmd_w.write(cmd) ? c.commands_written : c.write_failures) += 1;
    (status_w.write(wire::encode_status(d, drone)) ? c.status_written : c.write_failures) += 1;
  };
  while (!stop.requested()) {
    const double now = mesh::wall_now_s();
    const double wait_s = std::clamp(avoid.next_decision_due_s().value_or(now + 0.05) - now, 0.0005, 0.05);
    std::optional<Input> in = inbox.wait_take(std::chrono::duration<double>(wait_s));
    const double t = mesh::wall_now_s();
    if (in) {
      if (const auto* o = std::get_if<nav_msgs::msg::Odometry>(&*in)) {
        // The heading too: the gaze (active yaw) turns from it; the velocity as decode_own_velocity's.
        if (auto v = wire::decode_odometry(*o)) {
          avoid.on_odometry({v->stamp_s, v->v_world_mps}, t, geometry::yaw_of(v->q_world_body));
        } else {
          ++c.refused_decode;
        }
      } else if (const auto* p = std::get_if<Preferred>(&*in)) {
        if (auto v = wire::decode_velocity(p->m)) avoid.on_preferred(*v, t); else ++c.refused_decode;
      } else if (const auto* r = std::get_if<orcamesh_msgs::msg::RelativeStates>(&*in)) {
        if (auto s = wire::decode_relative_states(*r)) act(avoid.on_relative_states(*s, t)); else ++c.refused_decode;
      }
    }
    act(avoid.poll(t));
    for (const node::InputChange& ch : avoid.take_input_changes()) {
      if (ch.lost) spdlog::warn("avoidance[{}]: {} lost (deadline missed; the core hovers once it is stale)", drone, to_string(ch.input));
      else spdlog::info("avoidance[{}]: {} back", drone, to_string(ch.input));
    }
  }
  inbox.close();
  c.inbox_dropped = inbox.dropped();
  c.rejected_samples = mesh::rejected_samples(participant.stats());
  return c;
}

}  // namespace orcamesh::avoidance_service
