// orcamesh_avoidance: one drone's 3-D ORCA avoidance on the mesh. A shell: options,
// participant, node::AvoidanceNode (every decision about time), run, report.
//
//   reads  rt/<drone>/odometry            nav_msgs/Odometry            sensor   own velocity v_i
//          rt/<drone>/preferred_velocity  geometry_msgs/TwistStamped   control  the pilot
//          rt/<drone>/relative_states     orcamesh_msgs/RelativeStates control  the estimator
//   writes rt/<drone>/cmd_velocity        geometry_msgs/TwistStamped   control  safe velocity
//          rt/<drone>/avoidance/status    orcamesh_msgs/AvoidanceStatus status per decision
// Only this drone's own topics: a drone knows of others only through its camera.
// When it decides and what a lost input does: node/avoidance_node.hpp, node/timing.hpp. A
// deadline miss only wakes the worker; the node decides from its clock (wall time).
// Malformed samples are refused by the mesh's validator or the wire decode, hostile stamps by
// the node: all counted, none commanded. Final line: node::CountersLine (counters.hpp).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <variant>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "orcamesh/drone/drone_setup.hpp"
#include "orcamesh/drone/node_params.hpp"
#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/node/counters.hpp"
#include "orcamesh/wire/wire.hpp"

namespace mesh = orcamesh::mesh;
namespace node = orcamesh::node;
namespace wire = orcamesh::wire;

namespace {
struct Wake {};
struct Preferred {
  Preferred(const geometry_msgs::msg::TwistStamped& t) : m(t) {}  // NOLINT: implicit, for the inbox
  geometry_msgs::msg::TwistStamped m;
};
using Input = std::variant<nav_msgs::msg::Odometry, Preferred, orcamesh_msgs::msg::RelativeStates, Wake>;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"orcamesh_avoidance: 3-D ORCA on one drone (core orcamesh::avoidance, node node::AvoidanceNode).\n"
               "Reads rt/<drone>/odometry, preferred_velocity, relative_states; writes rt/<drone>/cmd_velocity and\n"
               "avoidance/status. Parameters from --scenario (as the in-process runner), timing from node/timing.hpp."};
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  int rt_priority = 0;
  mesh::add_rt_priority_option(app, rt_priority);
  orcamesh::drone::DroneSetupOptions setup_options;
  setup_options.add_to(app);
  CLI11_PARSE(app, argc, argv);
  try {
    spdlog::set_default_logger(spdlog::stderr_color_mt("avoidance"));  // stdout: the counters line only
    auto& stop = mesh::ShutdownSignal::install();
    const mesh::MeshConfig cfg = mesh_options.resolve();
    if (const auto& file = mesh_options.config_file()) file->reject_unknown_keys();  // mesh: only
    const orcamesh::drone::DroneSetup setup = setup_options.load(cfg.drone);
    const auto params = orcamesh::drone::make_node_params(setup.params, setup.pipeline.states_on,
                                                          setup.scenario.camera.rate_hz);
    node::AvoidanceNode avoid(params.avoidance);
    mesh::apply_rt_priority(rt_priority, "avoidance " + cfg.drone);  // before any DDS thread exists
    mesh::Participant participant(cfg, "avoidance");
    mesh::BoundedQueue<Input> inbox(256);
    const double deadline_s = params.avoidance.timing.control_deadline_s;
    auto odom_r = mesh::make_inbox_reader<nav_msgs::msg::OdometryPubSubType>(
        participant, mesh::topics::odometry, mesh::QosKind::sensor, inbox, deadline_s, Wake{});
    auto pref_r = mesh::make_inbox_reader<geometry_msgs::msg::TwistStampedPubSubType>(
        participant, mesh::topics::preferred_velocity, mesh::QosKind::control, inbox, deadline_s, Wake{});
    auto rel_r = mesh::make_inbox_reader<orcamesh_msgs::msg::RelativeStatesPubSubType>(
        participant, mesh::topics::relative_states, mesh::QosKind::control, inbox, deadline_s, Wake{});
    auto cmd_w = participant.make_writer<geometry_msgs::msg::TwistStampedPubSubType>(mesh::topics::cmd_velocity,
                                                                                     mesh::QosKind::control);
    auto status_w = participant.make_writer<orcamesh_msgs::msg::AvoidanceStatusPubSubType>(
        mesh::topics::avoidance_status, mesh::QosKind::status);
    spdlog::info("avoidance[{}]: up ({}), ellipsoid r={} m h={} m, tau={} s, vmax={} m/s", cfg.drone, setup.source,
                 setup.params.avoidance.shape.radius_xy_m, setup.params.avoidance.shape.half_height_m,
                 setup.params.avoidance.time_horizon_s, setup.params.avoidance.max_speed_mps);

    std::uint64_t refused = 0, commands = 0, statuses = 0, write_failures = 0;
    orcamesh::avoidance::Mode mode = orcamesh::avoidance::Mode::kHoverNoPreferred;
    auto act = [&](const std::optional<node::AvoidanceOutput>& out) {
      if (!out) return;
      orcamesh::avoidance::Decision d = out->decision;
      d.stamp_s = out->stamp_s;  // stamped with its data's measurement time
      if (d.mode != mode) spdlog::info("avoidance[{}]: mode {} -> {}", cfg.drone, to_string(mode), to_string(d.mode));
      mode = d.mode;
      (cmd_w.write(wire::encode_velocity({d.stamp_s, d.cmd_velocity_mps})) ? commands : write_failures) += 1;
      (status_w.write(wire::encode_status(d, cfg.drone)) ? statuses : write_failures) += 1;
    };
    while (!stop.requested()) {
      const double now = mesh::wall_now_s();
      const double wait_s = std::clamp(avoid.next_decision_due_s().value_or(now + 0.05) - now, 0.0005, 0.05);
      std::optional<Input> in = inbox.wait_take(std::chrono::duration<double>(wait_s));
      const double t = mesh::wall_now_s();
      if (in) {
        if (const auto* o = std::get_if<nav_msgs::msg::Odometry>(&*in)) {
          if (auto v = wire::decode_own_velocity(*o)) avoid.on_odometry(*v, t); else ++refused;
        } else if (const auto* p = std::get_if<Preferred>(&*in)) {
          if (auto v = wire::decode_velocity(p->m)) avoid.on_preferred(*v, t); else ++refused;
        } else if (const auto* r = std::get_if<orcamesh_msgs::msg::RelativeStates>(&*in)) {
          if (auto s = wire::decode_relative_states(*r)) act(avoid.on_relative_states(*s, t)); else ++refused;
        }
      }
      act(avoid.poll(t));
      for (const node::InputChange& c : avoid.take_input_changes()) {
        if (c.lost) spdlog::warn("avoidance[{}]: {} lost (deadline missed; the core hovers once it is stale)", cfg.drone, to_string(c.input));
        else spdlog::info("avoidance[{}]: {} back", cfg.drone, to_string(c.input));
      }
    }
    inbox.close();
    node::CountersLine line{"avoidance", cfg.drone, {}};
    node::add_fields(line, avoid.counters());
    line.add("refused_decode", static_cast<double>(refused)).add("commands_written", static_cast<double>(commands));
    line.add("status_written", static_cast<double>(statuses)).add("write_failures", static_cast<double>(write_failures));
    line.add("inbox_dropped", static_cast<double>(inbox.dropped()));
    line.add("rejected_samples", static_cast<double>(mesh::rejected_samples(participant.stats())));
    std::printf("%s\n", node::format_counters_line(line).c_str());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("orcamesh_avoidance: {}", e.what());
    return 1;
  }
}
