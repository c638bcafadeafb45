// orcamesh_estimator: one drone's relative-state estimator, a thin shell over
// orcamesh::estimation::RelativeEstimator (the paper's Kalman filter), with its core parameters
// from the same plain scenario file (and its pipeline: section) as the in-process trial runner
// (drone::load_drone_setup(--scenario, drone).params.estimator: camera intrinsics and
// mount, vehicle velocity gain and command timeout, hull offset, the experiment's noise and
// track-lifetime settings) and the tag id -> drone map of that setup's detector parameters.
// --config only carries the `mesh:` section.
//
//   reads  rt/<drone>/detections      orcamesh_msgs/Detections      control QoS
//          rt/<drone>/odometry        nav_msgs/Odometry             sensor QoS + deadline
//          rt/<drone>/cmd_velocity    geometry_msgs/TwistStamped    control QoS
//   writes rt/<drone>/relative_states orcamesh_msgs/RelativeStates  control QoS, after every
//                                     applied detection frame and odometry sample
//                                     (--states-on inputs, the default: 90 Hz), or after
//                                     every applied frame only (--states-on frames: 30 Hz;
//                                     on odometry too while no frame came within three
//                                     frame periods, so a drone without its detector
//                                     still gets states, well within the avoidance's
//                                     200 ms deadline)
// Only its own drone's topics: a drone knows of the others only through its camera.
//
// Threads: DDS callbacks only push the sample (or the event) into one bounded queue; one
// worker thread (main) converts, feeds the core and publishes, in arrival order.
//
// Reaction to deadline misses of its inputs (documented in --help):
//   odometry     : own velocity and attitude are unknown, so the estimate cannot be trusted:
//                  relative_states are NOT published until odometry returns. The avoidance
//                  service then misses its relative_states deadline and hovers ("not flying
//                  blind"). Counted.
//   detections   : (detector gone) states keep being published on odometry; tracks coast (their
//                  covariance grows, tracked = false) and are dropped after drop_after_s.
//                  Counted.
//   cmd_velocity : nothing extra: the core's model already assumes the flight controller
//                  hovers once the last command is older than command_timeout_s, as it does.
//                  Counted.
#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <variant>

#include <CLI/CLI.hpp>

#include "orcamesh/config/config.hpp"
#include "orcamesh/estimation/relative_estimator.hpp"
#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/drone/drone_setup.hpp"

namespace mesh = orcamesh::mesh;
namespace est = orcamesh::estimation;
namespace vision = orcamesh::vision;

namespace {

using DetT = orcamesh_msgs::msg::DetectionsPubSubType;
using OdomT = nav_msgs::msg::OdometryPubSubType;
using TwistT = geometry_msgs::msg::TwistStampedPubSubType;
using StatesT = orcamesh_msgs::msg::RelativeStatesPubSubType;

constexpr const char* kHelp =
    "orcamesh_estimator: relative-state EKF of one drone (core: orcamesh::estimation::RelativeEstimator).\n"
    "Topics (drone = --drone or mesh.drone of --config; only its own):\n"
    "  reads  rt/<drone>/detections (orcamesh_msgs/Detections; control QoS, deadline --detections-deadline)\n"
    "         rt/<drone>/odometry (nav_msgs/Odometry, twist in body axes; sensor QoS, deadline\n"
    "         --odometry-deadline)\n"
    "         rt/<drone>/cmd_velocity (geometry_msgs/TwistStamped, world axes; control QoS)\n"
    "  writes rt/<drone>/relative_states (orcamesh_msgs/RelativeStates; control QoS) after every applied\n"
    "         detection frame and odometry sample (--states-on inputs), or after every applied frame only\n"
    "         (--states-on frames; on odometry too while no frame was applied within three frame periods):\n"
    "         the avoidance decides on each, so this sets the rate of relative_states, cmd_velocity and\n"
    "         avoidance/status, 90 or 30 Hz each\n"
    "Deadline misses: odometry -> relative_states are withheld until odometry returns (avoidance then\n"
    "  hovers on its own deadline); detections -> tracks coast and are dropped after drop_after_s;\n"
    "  cmd_velocity -> none (the model assumes hover after command_timeout_s). All counted.\n"
    "Parameters (--scenario FILE, required): the plain scenario file the simulator reads, with its\n"
    "  pipeline: section (trial K of an experiment: orcamesh_experiments EXP --write-trial K --out FILE);\n"
    "  the core's parameters are exactly the in-process runner's\n"
    "  (drone::load_drone_setup -> make_pipeline_params: the scenario's camera, camera mount, dynamics\n"
    "  and tag layout; the pipeline section's pixel_sigma_px, distance_sigma_abs_m,\n"
    "  distance_sigma_rel, other_accel_psd, coast_after_s, drop_after_s; core defaults otherwise).\n"
    "  The tag id -> drone map is the same setup's (every drone of the scenario).\n"
    "  --config FILE carries only the mesh: section (any other key is refused).\n"
    "Exit: SIGINT/SIGTERM stop it cleanly and print its counters.";

enum class Lost { odometry, detections, command };
using Input = std::variant<orcamesh_msgs::msg::Detections, nav_msgs::msg::Odometry, geometry_msgs::msg::TwistStamped,
                           Lost>;

vision::DetectionFrame to_frame(const orcamesh_msgs::msg::Detections& m, const std::map<int, std::string>& tag_to_drone,
                                std::map<std::string, int>& last_tag) {
  vision::DetectionFrame f;
  f.stamp_s = mesh::to_seconds(m.header().stamp());
  for (const auto& t : m.detections()) {
    vision::TagDetection d;
    d.tag_id = t.tag_id();
    if (const auto it = tag_to_drone.find(t.tag_id()); it != tag_to_drone.end()) {
      d.drone = it->second;
      last_tag[d.drone] = t.tag_id();
    }
    d.centre_px = Eigen::Vector2d(t.center().x_px(), t.center().y_px());
    for (int k = 0; k < 4; ++k) d.corners_px[k] = Eigen::Vector2d(t.corners()[k].x_px(), t.corners()[k].y_px());
    d.decision_margin = t.decision_margin();
    d.hamming = t.hamming();
    d.distance_m = t.distance_m();
    f.detections.push_back(std::move(d));
  }
  return f;
}

est::OdometrySample to_odometry(const nav_msgs::msg::Odometry& m) {
  const auto& q = m.pose().pose().orientation();
  const auto& v = m.twist().twist().linear();
  return est::OdometrySample::from_body_velocity(mesh::to_seconds(m.header().stamp()), est::Vec3(v.x(), v.y(), v.z()),
                                                 est::Quat(q.w(), q.x(), q.y(), q.z()));
}

orcamesh_msgs::msg::RelativeStates to_message(const est::Snapshot& s, const std::string& drone,
                                              const std::map<std::string, int>& last_tag) {
  orcamesh_msgs::msg::RelativeStates m;
  m.header().stamp(mesh::from_seconds(s.stamp_s));
  m.header().frame_id("world");
  m.drone(drone);
  for (const auto& t : s.tracks) {
    orcamesh_msgs::msg::RelativeState r;
    r.other_drone(t.drone);
    const auto it = last_tag.find(t.drone);
    r.other_tag_id(it != last_tag.end() ? it->second : -1);
    r.p_rel_world().x(t.p_rel_world_m.x());
    r.p_rel_world().y(t.p_rel_world_m.y());
    r.p_rel_world().z(t.p_rel_world_m.z());
    r.v_rel_world().x(t.v_rel_world_mps.x());
    r.v_rel_world().y(t.v_rel_world_mps.y());
    r.v_rel_world().z(t.v_rel_world_mps.z());
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) r.covariance()[static_cast<std::size_t>(6 * i + j)] = t.covariance(i, j);
    r.tracked(t.status == est::TrackStatus::kTracked);
    r.age_s(t.age_s);
    r.track_duration_s(std::max(0.0, s.stamp_s - t.born_s));
    m.states().push_back(std::move(r));
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kHelp};
  double odometry_deadline_s = 0.2, detections_deadline_s = 0.2, command_deadline_s = 0.5, duration_s = 0.0;
  std::string states_on = "inputs";
  app.add_option("--states-on", states_on,
                 "when relative_states are published: inputs (every applied frame and odometry sample) or frames "
                 "(every applied frame; odometry too while frames are missing)")
      ->check(CLI::IsMember({"inputs", "frames"}))
      ->capture_default_str();
  app.add_option("--odometry-deadline", odometry_deadline_s, "odometry deadline, s (>= 0.1, the writers' offer)")
      ->check(CLI::Range(0.1, 60.0));
  app.add_option("--detections-deadline", detections_deadline_s, "detections deadline, s (>= 0.1)")
      ->check(CLI::Range(0.1, 60.0));
  app.add_option("--cmd-deadline", command_deadline_s, "cmd_velocity deadline, s (>= 0.1)")->check(CLI::Range(0.1, 60.0));
  app.add_option("--duration", duration_s, "stop after this many seconds of wall time (0: until SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 1e6));
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  int rt_priority = 0;
  mesh::add_rt_priority_option(app, rt_priority);
  orcamesh::drone::DroneSetupOptions setup_options;
  setup_options.add_to(app);
  CLI11_PARSE(app, argc, argv);

  try {
    auto& stop = mesh::ShutdownSignal::install();
    const mesh::MeshConfig cfg = mesh_options.resolve();
    const std::string drone = cfg.drone;
    if (const auto& file = mesh_options.config_file()) file->reject_unknown_keys();  // mesh: only
    const orcamesh::drone::DroneSetup setup = setup_options.load(drone);
    const est::EstimatorParams& params = setup.params.estimator;  // own_drone == drone
    // The Detections message carries tag ids only: the map is the setup's detector map.
    const std::map<int, std::string>& tag_to_drone = setup.params.detector.tag_to_drone;
    est::RelativeEstimator estimator(params);

    mesh::apply_rt_priority(rt_priority, std::string("estimator ") + cfg.drone);  // before any DDS thread exists
    mesh::Participant participant(cfg, "estimator");
    auto writer = participant.make_writer<StatesT>(mesh::topics::relative_states, mesh::QosKind::control);
    mesh::BoundedQueue<Input> inbox(256);

    mesh::ReaderHandlers<orcamesh_msgs::msg::Detections> hd;
    hd.on_sample = [&](const orcamesh_msgs::msg::Detections& m, const mesh::SampleMeta&) { inbox.put(m); };
    hd.events.on_deadline_missed = [&](const mesh::DeadlineMissed&) { inbox.put(Lost::detections); };
    mesh::EndpointOptions od;
    od.deadline_s = detections_deadline_s;
    auto det_reader = participant.make_reader<DetT>(mesh::topics::detections, mesh::QosKind::control, std::move(hd), od);

    mesh::ReaderHandlers<nav_msgs::msg::Odometry> ho;
    ho.on_sample = [&](const nav_msgs::msg::Odometry& m, const mesh::SampleMeta&) { inbox.put(m); };
    ho.events.on_deadline_missed = [&](const mesh::DeadlineMissed&) { inbox.put(Lost::odometry); };
    mesh::EndpointOptions oo;
    oo.deadline_s = odometry_deadline_s;
    auto odom_reader = participant.make_reader<OdomT>(mesh::topics::odometry, mesh::QosKind::sensor, std::move(ho), oo);

    mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> hc;
    hc.on_sample = [&](const geometry_msgs::msg::TwistStamped& m, const mesh::SampleMeta&) { inbox.put(m); };
    hc.events.on_deadline_missed = [&](const mesh::DeadlineMissed&) { inbox.put(Lost::command); };
    mesh::EndpointOptions oc;
    oc.deadline_s = command_deadline_s;
    auto cmd_reader = participant.make_reader<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control, std::move(hc), oc);

    std::fprintf(stderr,
                 "estimator %s: %s (seed %llu), %zu mapped tags, hull offset %.3f m, camera %dx%d fx=%.3f px at "
                 "[%.3f, %.3f, %.3f] m, velocity gain %.3f /s, other accel psd %.3f\n",
                 drone.c_str(), setup.source.c_str(), static_cast<unsigned long long>(setup.scenario.seed), tag_to_drone.size(), params.hull_offset_m,
                 params.camera.width_px, params.camera.height_px, params.camera.fx_px, params.t_body_camera_m.x(),
                 params.t_body_camera_m.y(), params.t_body_camera_m.z(), params.velocity_gain_per_s,
                 params.other_accel_psd);
    std::map<std::string, int> last_tag;
    bool odometry_lost = false;
    const bool states_on_frames = states_on == "frames";
    std::optional<std::chrono::steady_clock::time_point> last_frame_applied;
    // Frames count as missing after three frame periods (0.1 s at 30 Hz): soon enough that the
    // avoidance's 200 ms relative_states deadline does not fire when the detector drops out.
    const double frames_missing_after_s = 3.0 / setup.scenario.camera.rate_hz;
    auto frames_missing = [&] {
      return !last_frame_applied || std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                                  *last_frame_applied).count() > frames_missing_after_s;
    };
    std::uint64_t published_on_odometry = 0;
    std::uint64_t published = 0, publish_failures = 0, withheld = 0, odometry_misses = 0, detection_misses = 0,
                  command_misses = 0;
    const auto start = std::chrono::steady_clock::now();
    auto publish = [&] {
      if (odometry_lost) {
        ++withheld;
        return;
      }
      if (writer.write(to_message(estimator.snapshot(), drone, last_tag))) ++published;
      else ++publish_failures;
    };
    while (!stop.requested()) {
      if (duration_s > 0.0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= duration_s) {
        break;
      }
      std::optional<Input> in = inbox.wait_take(std::chrono::milliseconds(100));
      if (!in) continue;
      if (const auto* d = std::get_if<orcamesh_msgs::msg::Detections>(&*in)) {
        const est::FrameOutcome o = estimator.add_detections(to_frame(*d, tag_to_drone, last_tag));
        if (o.frame == est::Outcome::kApplied) {
          last_frame_applied = std::chrono::steady_clock::now();
          publish();
        }
      } else if (const auto* odo = std::get_if<nav_msgs::msg::Odometry>(&*in)) {
        const est::Outcome o = estimator.add_odometry(to_odometry(*odo));
        if (o != est::Outcome::kRejectedNonFinite && o != est::Outcome::kRejectedStale) {
          if (odometry_lost) std::fprintf(stderr, "estimator %s: odometry back, publishing again\n", drone.c_str());
          odometry_lost = false;
        }
        if (o == est::Outcome::kApplied && (!states_on_frames || frames_missing())) {
          const std::uint64_t before = published;
          publish();
          published_on_odometry += published - before;
        }
      } else if (const auto* c = std::get_if<geometry_msgs::msg::TwistStamped>(&*in)) {
        const auto& v = c->twist().linear();
        estimator.add_command({mesh::to_seconds(c->header().stamp()), est::Vec3(v.x(), v.y(), v.z())});
      } else {
        switch (std::get<Lost>(*in)) {
          case Lost::odometry:
            if (!odometry_lost) std::fprintf(stderr, "estimator %s: odometry deadline missed, withholding states\n", drone.c_str());
            odometry_lost = true;
            ++odometry_misses;
            break;
          case Lost::detections: ++detection_misses; break;
          case Lost::command: ++command_misses; break;
        }
      }
    }
    inbox.close();
    const est::Counters& k = estimator.counters();
    std::printf("estimator %s: states_on=%s published=%llu published_on_odometry=%llu withheld=%llu "
                "publish_failures=%llu odometry_applied=%llu frames_applied=%llu detections_applied=%llu "
                "commands_applied=%llu tracks_born=%llu "
                "tracks_dropped=%llu rejected_gate=%llu rejected_non_finite=%llu rejected_stale=%llu no_attitude=%llu "
                "deadline_misses_odometry=%llu deadline_misses_detections=%llu deadline_misses_cmd=%llu "
                "inbox_dropped=%zu tracks_now=%zu\n",
                drone.c_str(), states_on.c_str(), (unsigned long long)published,
                (unsigned long long)published_on_odometry, (unsigned long long)withheld,
                (unsigned long long)publish_failures, (unsigned long long)k.odometry_applied,
                (unsigned long long)k.frames_applied, (unsigned long long)k.detections_applied,
                (unsigned long long)k.commands_applied, (unsigned long long)k.tracks_born,
                (unsigned long long)k.tracks_dropped, (unsigned long long)k.rejected_gate_detection,
                (unsigned long long)k.rejected_non_finite, (unsigned long long)k.rejected_stale,
                (unsigned long long)k.no_attitude, (unsigned long long)odometry_misses,
                (unsigned long long)detection_misses, (unsigned long long)command_misses, inbox.dropped(),
                estimator.snapshot().tracks.size());
    for (const auto& t : estimator.snapshot().tracks) {
      std::printf("track %s p_rel=%.3f,%.3f,%.3f v_rel=%.3f,%.3f,%.3f tracked=%d age_s=%.3f\n", t.drone.c_str(),
                  t.p_rel_world_m.x(), t.p_rel_world_m.y(), t.p_rel_world_m.z(), t.v_rel_world_mps.x(),
                  t.v_rel_world_mps.y(), t.v_rel_world_mps.z(), t.status == est::TrackStatus::kTracked ? 1 : 0,
                  t.age_s);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orcamesh_estimator: %s\n", e.what());
    return 1;
  }
}
