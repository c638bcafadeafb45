// orcamesh_pilot: one drone's human operator on the mesh. A shell: options, participant,
// world::PilotNode (the clock and blind decisions, pilot_node.hpp), run, report.
//
//   writes rt/<drone>/preferred_velocity  geometry_msgs/TwistStamped (frame "world")  --rate Hz
//   reads  rt/world/mocap                 orcamesh_msgs/MocapFrame (every pilot's clock; scripted
//                                         pilots that watch also see the scene in it)
// Pilots are world-side, not drone processes: like the paper's operators they watch the real
// scene (here the motion-capture truth) and move the sticks. No drone process reads mocap.
// The callback keeps the newest frame with its wall reception time; the worker hands each to the
// node as it arrives (samples fall on the world clock's --rate Hz grid) and ticks it between
// frames (a lost view). stderr: spdlog; stdout: the final node::CountersLine (counters.hpp):
//   counters pilot <drone>: published=N blind=N no_clock=N refused_views=N clock_resets=N
//                           rejected_samples=N   (frames refused at reception: malformed, or
//                           stamped more than 0.5 s ahead of the wall clock)
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/node/counters.hpp"
#include "orcamesh/node/timing.hpp"
#include "orcamesh/wire/twist.hpp"
#include "orcamesh/wire/world.hpp"
#include "orcamesh/world/pilot_node.hpp"
#ifdef ORCAMESH_HAVE_GAMEPAD
#include "orcamesh/gamepad/gamepad.hpp"
#endif

namespace mesh = orcamesh::mesh;
namespace world = orcamesh::world;
namespace wire = orcamesh::wire;

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("pilot"));  // stdout: the counters line only
  CLI::App app{
      "orcamesh_pilot: the human operator of one drone (scripted from the scenario, or a gamepad)\n"
      "Writes rt/<drone>/preferred_velocity (TwistStamped, frame 'world', control QoS) at --rate Hz, stamped on "
      "the clock of rt/world/mocap (read by every pilot; scripted pilots also watch the scene in it). Nothing is "
      "published before the first mocap frame. --drone names the drone flown."};
  std::string scenario_path;
  double rate_hz = 20.0;
  world::PilotNodeParams params;
  bool use_gamepad = false;
  int gamepad_index = -1;
  app.add_option("--scenario", scenario_path,
                 "scenario YAML file (trial K of an experiment: orcamesh_experiments EXP --write-trial K --out FILE): "
                 "the pilot of --drone is taken from it")
      ->required();
  app.add_option("--rate", rate_hz, "publication rate, Hz of the world's (mocap) clock (>= 10)")->check(CLI::Range(10.0, 1000.0));
  app.add_option("--view-timeout", params.view_timeout_s, "a mocap view older than this (s) counts as lost: publish zero")
      ->check(CLI::Range(0.05, 10.0));
  app.add_flag("--gamepad", use_gamepad, "fly with a gamepad/joystick (SDL2) instead of the scenario's pilot");
  app.add_option("--gamepad-index", gamepad_index, "SDL joystick index (default: the scenario's pilot.device_index)");
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  CLI11_PARSE(app, argc, argv);

  try {
    auto& stop = mesh::ShutdownSignal::install();
    const mesh::MeshConfig cfg = mesh_options.resolve();
    const world::Scenario sc = world::load_scenario_file(scenario_path);
    const std::size_t self = sc.index_of(cfg.drone);
    world::PilotSpec spec = sc.drones[self].pilot;
    if (use_gamepad) spec.type = world::PilotSpec::Type::gamepad;
    if (gamepad_index >= 0) spec.device_index = gamepad_index;
    std::unique_ptr<world::Pilot> pilot;
    if (spec.type == world::PilotSpec::Type::gamepad) {
#ifdef ORCAMESH_HAVE_GAMEPAD
      auto pad = std::make_unique<orcamesh::gamepad::GamepadPilot>(spec);
      spdlog::info("orcamesh_pilot: {} flown with gamepad '{}'", cfg.drone, pad->device_name());
      pilot = std::move(pad);
#else
      throw std::runtime_error("this build has no gamepad support (SDL2)");
#endif
    } else {
      pilot = world::make_scripted_pilot(sc, self);
    }
    const bool watches = world::watches_scene(spec.type);
    std::vector<std::string> drones;
    for (const auto& d : sc.drones) drones.push_back(d.name);
    params.period_s = 1.0 / rate_hz;
    world::PilotNode node(std::move(pilot), watches, std::move(drones), params);

    mesh::Participant participant(cfg, "pilot");
    auto writer = participant.make_writer<geometry_msgs::msg::TwistStampedPubSubType>(mesh::topics::preferred_velocity,
                                                                                      mesh::QosKind::control);
    using View = std::pair<wire::MocapSample, double>;  // the frame, its wall reception time
    // Every frame, in order: the node's grid needs the frame at each point, and a pilot woken
    // late must not lose the frames in between (1 s of 100 Hz motion capture; older dropped).
    mesh::BoundedQueue<View> views(100);
    mesh::ReaderHandlers<orcamesh_msgs::msg::MocapFrame> h;
    h.on_sample = [&views](const orcamesh_msgs::msg::MocapFrame& m, const mesh::SampleMeta&) {
      const double received_s = mesh::wall_now_s();
      if (auto s = wire::decode_mocap(m)) views.put({std::move(s).value(), received_s});
    };
    // The world's stamps never run ahead of the wall clock (the sim stamps measurement time at
    // rate factors up to 1; real motion capture, wall time): a frame stamped further ahead is
    // refused at reception. Ten such frames in a row would otherwise re-anchor the node on their
    // clock (restarting the operator's script), and samples near 2^31 s do not encode.
    h.validate = mesh::stamp_guard<orcamesh_msgs::msg::MocapFrame>(orcamesh::node::timing::kMaxStampAhead_s);
    // No deadline or lease asked: the node judges the views itself (blind, no_clock) and the
    // pilot acts on no DDS event; each would cost timer wake-ups per frame (watch_reader in
    // deploy/qos/orcamesh_qos.xml).
    mesh::EndpointOptions mocap_options;
    mocap_options.profile = "watch_reader";
    auto mocap_reader = participant.make_reader<orcamesh_msgs::msg::MocapFramePubSubType>(
        mesh::topics::mocap, mesh::QosKind::control, std::move(h), mocap_options, mesh::topics::world);
    spdlog::info("orcamesh_pilot: {} pilot '{}' at {:.1f} Hz, on the clock of rt/world/mocap{}", cfg.drone,
                 world::pilot_type_name(spec.type), rate_hz, watches ? " (and watching it)" : "");

    // Samples are due on the world's clock (node: a grid of --rate Hz of mocap time, acted on
    // as the view arrives); between views the loop wakes at the rate to notice a lost view.
    std::uint64_t published = 0;
    auto publish = [&](const std::optional<world::PilotSample>& s) {
      if (s && writer.write(wire::encode_velocity({s->stamp_s, s->v_world_mps}))) ++published;
    };
    const auto period = std::chrono::duration<double>(1.0 / rate_hz);
    while (!stop.requested()) {
      if (std::optional<View> v = views.wait_take(period)) {
        publish(node.on_view(v->first.frame.stamp_s, v->first.names, v->first.frame.bodies, v->second));
      }
      publish(node.tick(mesh::wall_now_s()));
    }
    views.close();
    orcamesh::node::CountersLine line{"pilot", cfg.drone, {}};
    line.add("published", static_cast<double>(published)).add("blind", static_cast<double>(node.counters().blind));
    line.add("no_clock", static_cast<double>(node.counters().no_clock));
    line.add("refused_views", static_cast<double>(node.counters().refused_views));
    line.add("clock_resets", static_cast<double>(node.counters().clock_resets));
    line.add("views_dropped", static_cast<double>(views.dropped()));
    line.add("rejected_samples", static_cast<double>(mesh::rejected_samples(participant.stats())));
    std::printf("%s\n", orcamesh::node::format_counters_line(line).c_str());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("orcamesh_pilot: {}", e.what());
    return 1;
  }
}
