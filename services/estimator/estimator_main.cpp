// orcamesh_estimator: one drone's relative-state estimator (the paper's Kalman filter) on the
// mesh. A shell: options, participant, node::EstimatorNode (every decision about time), run,
// report.
//
//   reads  rt/<drone>/detections      orcamesh_msgs/Detections     control  (each detection names its drone)
//          rt/<drone>/odometry        nav_msgs/Odometry            sensor
//          rt/<drone>/cmd_velocity    geometry_msgs/TwistStamped   control  (v_i*, the model's input)
//   writes rt/<drone>/relative_states orcamesh_msgs/RelativeStates control
// Only its own drone's topics: a drone knows of the others only through its camera.
// When it publishes, withholds, and what a lost input does: node/estimator_node.hpp and the
// timing contract node/timing.hpp (--states-on inputs: after every applied frame and odometry
// sample, 90 Hz; frames: after every applied frame, 30 Hz, and on odometry only while frames are
// missing). A deadline miss only wakes the worker. Final line: node::CountersLine.
#include <chrono>
#include <cstdio>
#include <exception>
#include <map>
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
using Input = std::variant<orcamesh_msgs::msg::Detections, nav_msgs::msg::Odometry, geometry_msgs::msg::TwistStamped,
                           Wake>;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"orcamesh_estimator: relative-state EKF of one drone (core estimation::RelativeEstimator, node\n"
               "node::EstimatorNode). Reads rt/<drone>/detections, odometry, cmd_velocity; writes\n"
               "rt/<drone>/relative_states. Parameters from --scenario (as the in-process runner), timing from\n"
               "node/timing.hpp; odometry lost -> states withheld (the avoidance then hovers)."};
  std::string states_on;
  app.add_option("--states-on", states_on,
                 "inputs (after every applied frame and odometry sample) or frames (every applied frame; odometry "
                 "too while frames are missing); default: the scenario's pipeline.states_on")
      ->check(CLI::IsMember({"inputs", "frames"}));
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  int rt_priority = 0;
  mesh::add_rt_priority_option(app, rt_priority);
  orcamesh::drone::DroneSetupOptions setup_options;
  setup_options.add_to(app);
  CLI11_PARSE(app, argc, argv);
  try {
    spdlog::set_default_logger(spdlog::stderr_color_mt("estimator"));  // stdout: the counters line only
    auto& stop = mesh::ShutdownSignal::install();
    const mesh::MeshConfig cfg = mesh_options.resolve();
    if (const auto& file = mesh_options.config_file()) file->reject_unknown_keys();  // mesh: only
    const orcamesh::drone::DroneSetup setup = setup_options.load(cfg.drone);
    const node::StatesOn on = states_on.empty() ? setup.pipeline.states_on
                              : states_on == "frames" ? node::StatesOn::kFrames : node::StatesOn::kInputs;
    const auto params = orcamesh::drone::make_node_params(setup.params, on, setup.scenario.camera.rate_hz);
    node::EstimatorNode est(params.estimator);
    mesh::apply_rt_priority(rt_priority, "estimator " + cfg.drone);  // before any DDS thread exists
    mesh::Participant participant(cfg, "estimator");
    auto writer = participant.make_writer<orcamesh_msgs::msg::RelativeStatesPubSubType>(mesh::topics::relative_states,
                                                                                      mesh::QosKind::control);
    mesh::BoundedQueue<Input> inbox(256);
    const double deadline_s = params.estimator.timing.control_deadline_s;
    auto det_r = mesh::make_inbox_reader<orcamesh_msgs::msg::DetectionsPubSubType>(
        participant, mesh::topics::detections, mesh::QosKind::control, inbox, deadline_s, Wake{});
    auto odom_r = mesh::make_inbox_reader<nav_msgs::msg::OdometryPubSubType>(
        participant, mesh::topics::odometry, mesh::QosKind::sensor, inbox, deadline_s, Wake{});
    auto cmd_r = mesh::make_inbox_reader<geometry_msgs::msg::TwistStampedPubSubType>(
        participant, mesh::topics::cmd_velocity, mesh::QosKind::control, inbox,
        params.estimator.timing.vehicle_command_timeout_s, Wake{});
    spdlog::info("estimator[{}]: up ({}), states on {}, camera {}x{} fx={:.3f} px, velocity gain {:.3f} /s", cfg.drone,
                 setup.source, to_string(on), params.estimator.core.camera.width_px,
                 params.estimator.core.camera.height_px, params.estimator.core.camera.fx_px,
                 params.estimator.core.velocity_gain_per_s);

    std::map<std::string, int> tag_of;  // the newest tag id seen of each drone (other_tag_id)
    std::uint64_t refused = 0, written = 0, write_failures = 0;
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
            ++refused;
          }
        } else if (const auto* o = std::get_if<nav_msgs::msg::Odometry>(&*in)) {
          if (auto s = wire::decode_odometry(*o)) out = est.on_odometry(*s, t); else ++refused;
        } else if (const auto* c = std::get_if<geometry_msgs::msg::TwistStamped>(&*in)) {
          if (auto s = wire::decode_command(*c)) est.on_command(*s, t); else ++refused;
        }
      }
      est.poll(t);
      if (out) (writer.write(wire::encode_relative_states(out->states, cfg.drone, tag_of)) ? written : write_failures) += 1;
      for (const node::EstimatorInputChange& c : est.take_input_changes()) {
        if (c.lost) spdlog::warn("estimator[{}]: {} lost{}", cfg.drone, to_string(c.input),
                                 c.input == node::EstimatorInput::kOdometry ? ", withholding states" : ", tracks coast");
        else spdlog::info("estimator[{}]: {} back", cfg.drone, to_string(c.input));
      }
    }
    inbox.close();
    // The tracks at the stop, one line each (for a person; tests read them too):
    //   track <drone> p_rel=x,y,z v_rel=x,y,z tracked=0|1 age_s=a
    for (const auto& tr : est.estimator().snapshot().tracks) {
      std::printf("track %s p_rel=%.3f,%.3f,%.3f v_rel=%.3f,%.3f,%.3f tracked=%d age_s=%.3f\n", tr.drone.c_str(),
                  tr.p_rel_world_m.x(), tr.p_rel_world_m.y(), tr.p_rel_world_m.z(), tr.v_rel_world_mps.x(),
                  tr.v_rel_world_mps.y(), tr.v_rel_world_mps.z(), tr.status == orcamesh::estimation::TrackStatus::kTracked,
                  tr.age_s);
    }
    node::CountersLine line{"estimator", cfg.drone, {}};
    node::add_fields(line, est.counters());
    line.add("refused_decode", static_cast<double>(refused)).add("written", static_cast<double>(written));
    line.add("write_failures", static_cast<double>(write_failures)).add("inbox_dropped", static_cast<double>(inbox.dropped()));
    line.add("tracks_now", static_cast<double>(est.estimator().snapshot().tracks.size()));
    line.add("rejected_samples", static_cast<double>(mesh::rejected_samples(participant.stats())));
    std::printf("%s\n", node::format_counters_line(line).c_str());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("orcamesh_estimator: {}", e.what());
    return 1;
  }
}
