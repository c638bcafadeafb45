// orcamesh_pilot: one drone's human operator on the mesh (thin shell over world::Pilot).
//
//   writes rt/<drone>/preferred_velocity  geometry_msgs/TwistStamped (frame "world")  --rate Hz
//   reads  rt/world/mocap                 orcamesh_msgs/MocapFrame (scripted pilots that watch)
//
// Pilots are world-side, not drone processes: like the paper's operators they watch the real
// scene (here the motion-capture truth) and move the sticks. No drone process reads mocap.
//
// Time: every pilot (scripted, stationary, gamepad) runs on the world's clock, the mocap
// stamps, as the services that read its samples do: with the simulator that is simulated time
// (any rate factor), with real motion capture wall time. A pilot's own clock starts at the
// first mocap frame it sees (the operator's watch; start_time_s and reaction_time_s count from
// there). A sample computed from a fresh frame is stamped with that frame's stamp. Without a
// fresh frame (older than --view-timeout) it publishes zero (the operator lets go of the
// sticks), stamped with the last frame's stamp plus the time elapsed since it arrived; before
// the first frame it has no clock and publishes nothing (the avoidance's preferred_velocity
// deadline then holds the drone in hover).
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/world/pilot.hpp"
#ifdef ORCAMESH_HAVE_GAMEPAD
#include "orcamesh/gamepad/gamepad.hpp"
#endif

namespace mesh = orcamesh::mesh;
namespace world = orcamesh::world;

namespace {

using TwistT = geometry_msgs::msg::TwistStampedPubSubType;
using MocapT = orcamesh_msgs::msg::MocapFramePubSubType;

struct View {
  double stamp_s = 0.0;
  double received_wall_s = 0.0;
  std::vector<world::MocapFrame::Body> bodies;  // in scenario drone order
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "orcamesh_pilot: the human operator of one drone (scripted from the scenario, or a gamepad)\n"
      "Writes rt/<drone>/preferred_velocity (TwistStamped, frame 'world', control QoS) at --rate Hz, stamped on "
      "the clock of rt/world/mocap (read by every pilot; scripted pilots also watch the scene in it). Nothing is "
      "published before the first mocap frame. --drone names the drone flown."};
  std::string scenario_path;
  double rate_hz = 20.0;
  double view_timeout_s = 0.5;
  bool use_gamepad = false;
  int gamepad_index = -1;
  app.add_option("--scenario", scenario_path,
                 "scenario YAML file (trial K of an experiment: orcamesh_experiments EXP --write-trial K --out FILE): "
                 "the pilot of --drone is taken from it")
      ->required();
  app.add_option("--rate", rate_hz, "publication rate, Hz (>= 10)")->check(CLI::Range(10.0, 1000.0));
  app.add_option("--view-timeout", view_timeout_s, "a mocap view older than this (s) counts as lost: publish zero")
      ->check(CLI::Range(0.05, 10.0));
  app.add_flag("--gamepad", use_gamepad, "fly with a gamepad/joystick (SDL2) instead of the scenario's pilot");
  app.add_option("--gamepad-index", gamepad_index, "SDL joystick index (default: the scenario's pilot.device_index)");
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  CLI11_PARSE(app, argc, argv);

  try {
    auto& stop = mesh::ShutdownSignal::install();
    mesh::MeshConfig cfg = mesh_options.resolve();
    const world::Scenario sc = world::load_scenario_file(scenario_path);
    const std::size_t self = sc.index_of(cfg.drone);
    world::PilotSpec spec = sc.drones[self].pilot;
    if (use_gamepad) spec.type = world::PilotSpec::Type::gamepad;
    if (gamepad_index >= 0) spec.device_index = gamepad_index;

    std::unique_ptr<world::Pilot> pilot;
    if (spec.type == world::PilotSpec::Type::gamepad) {
#ifdef ORCAMESH_HAVE_GAMEPAD
      auto pad = std::make_unique<orcamesh::gamepad::GamepadPilot>(spec);
      std::fprintf(stderr, "orcamesh_pilot: %s flown with gamepad '%s'\n", cfg.drone.c_str(), pad->device_name().c_str());
      pilot = std::move(pad);
#else
      throw std::runtime_error("this build has no gamepad support (SDL2)");
#endif
    } else {
      pilot = world::make_scripted_pilot(sc, self);
    }
    const bool needs_view =
        spec.type == world::PilotSpec::Type::straight || spec.type == world::PilotSpec::Type::malicious;

    mesh::Participant participant(cfg, "pilot");
    auto writer = participant.make_writer<TwistT>(mesh::topics::preferred_velocity, mesh::QosKind::control);

    // Every pilot reads mocap: its stamps are the clock of the samples published.
    mesh::Latest<View> latest_view;
    mesh::Reader<MocapT> mocap_reader;
    {
      mesh::ReaderHandlers<orcamesh_msgs::msg::MocapFrame> h;
      h.on_sample = [&latest_view, &sc](const orcamesh_msgs::msg::MocapFrame& m, const mesh::SampleMeta&) {
        View v;
        v.stamp_s = mesh::to_seconds(m.header().stamp());
        v.received_wall_s = mesh::wall_now_s();
        v.bodies.resize(sc.drones.size());
        for (const auto& b : m.bodies()) {
          for (std::size_t i = 0; i < sc.drones.size(); ++i) {
            if (sc.drones[i].name != b.name()) continue;
            const auto& p = b.pose_world_body().position();
            const auto& q = b.pose_world_body().orientation();
            v.bodies[i].p_world_m = world::Vec3(p.x(), p.y(), p.z());
            v.bodies[i].q_world_body = world::Quat(q.w(), q.x(), q.y(), q.z());
            v.bodies[i].v_world_mps = world::Vec3(b.v_world().x(), b.v_world().y(), b.v_world().z());
          }
        }
        latest_view.put(std::move(v));
      };
      mocap_reader = participant.make_reader<MocapT>(mesh::topics::mocap, mesh::QosKind::control, std::move(h), {},
                                                     mesh::topics::world);
    }
    std::fprintf(stderr, "orcamesh_pilot: %s pilot '%s' at %.1f Hz, on the clock of rt/world/mocap%s\n",
                 cfg.drone.c_str(), world::pilot_type_name(spec.type), rate_hz,
                 needs_view ? " (and watching it)" : "");

    geometry_msgs::msg::TwistStamped out;
    out.header().frame_id("world");
    std::optional<View> view;
    double first_stamp_s = -1.0;
    std::uint64_t published = 0, blind = 0, no_clock = 0;
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / rate_hz));
    auto next = std::chrono::steady_clock::now();
    while (!stop.requested()) {
      next += period;
      if (std::optional<View> v = latest_view.try_take()) view = std::move(v);
      if (!view) {
        ++no_clock;  // no mocap frame yet: no time to stamp a sample with
        std::this_thread::sleep_until(next);
        continue;
      }
      world::Vec3 vel = world::Vec3::Zero();
      double stamp_s = 0.0;
      const double since_frame_s = mesh::wall_now_s() - view->received_wall_s;
      if (since_frame_s <= view_timeout_s) {
        if (first_stamp_s < 0.0) first_stamp_s = view->stamp_s;
        vel = pilot->preferred_velocity({view->stamp_s - first_stamp_s, needs_view ? &view->bodies : nullptr});
        stamp_s = view->stamp_s;
      } else {
        ++blind;  // no fresh view: sticks released, at the world time now
        stamp_s = view->stamp_s + since_frame_s;
      }
      if (!vel.allFinite()) vel = world::Vec3::Zero();
      out.header().stamp(mesh::from_seconds(stamp_s));
      out.twist().linear().x(vel.x());
      out.twist().linear().y(vel.y());
      out.twist().linear().z(vel.z());
      if (writer.write(out)) ++published;
      std::this_thread::sleep_until(next);
    }
    latest_view.close();
    std::printf("published=%llu blind=%llu no_clock=%llu\n", static_cast<unsigned long long>(published),
                static_cast<unsigned long long>(blind), static_cast<unsigned long long>(no_clock));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orcamesh_pilot: %s\n", e.what());
    return 1;
  }
  return 0;
}
