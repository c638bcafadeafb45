// orcamesh_avoidance: one drone's 3-D ORCA avoidance on the mesh (thin shell over
// orcamesh::avoidance::AvoidanceCore, parameters from the same plain scenario file as the
// trial runner via drone::load_drone_setup).
//
//   reads  rt/<drone>/odometry            nav_msgs/Odometry           sensor   own velocity v_i
//          rt/<drone>/preferred_velocity  geometry_msgs/TwistStamped  control  the pilot
//          rt/<drone>/relative_states     orcamesh_msgs/RelativeStates control the estimator
//   writes rt/<drone>/cmd_velocity        geometry_msgs/TwistStamped  control  safe velocity
//          rt/<drone>/avoidance/status    orcamesh_msgs/AvoidanceStatus status per update
// Only this drone's own topics: a drone knows of others only through its camera.
//
// When it decides: on every relative-states sample, and, when none arrives for 0.15 s, on its
// own (so that a dead estimator turns into hover commands, not silence). 0.15 s is after the
// estimator's own fallback (with --states-on frames it publishes on odometry once no frame came
// for three frame periods, 0.1 s at 30 Hz) and before the relative_states deadline (0.2 s):
// a frame that is merely late does not cause a second decision, and at 30 Hz states one
// period and a half (the threshold until then) was within the jitter of a busy machine.
// Its clock is the newest input stamp plus the steady time elapsed since it arrived, so the
// same core runs on wall-time stamps here and on simulated time in the trial runner.
// Deadline misses (reactions, all by the core's stamp checks, see avoidance.hpp):
//   preferred_velocity  -> hover (kHoverNoPreferred) once older than preferred_deadline_s
//   relative_states     -> hover (kHoverStaleRelative): never fly blind
//   odometry            -> hover (kHoverNoOdometry)
// Each miss is also logged once per episode. Samples the mesh's validator rejects (NaN,
// wrong sizes, unknown frames) and those the core rejects are counted, never commanded.
#include <chrono>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <variant>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "orcamesh/avoidance/avoidance.hpp"
#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/drone/drone_setup.hpp"

namespace mesh = orcamesh::mesh;
namespace avoidance = orcamesh::avoidance;
using orcamesh::geometry::Quat;
using orcamesh::geometry::Vec3;

namespace {

// With no relative state for this long the service decides on its own (see the header).
constexpr double kDecideAloneAfter_s = 0.15;

using OdomT = nav_msgs::msg::OdometryPubSubType;
using TwistT = geometry_msgs::msg::TwistStampedPubSubType;
using RelT = orcamesh_msgs::msg::RelativeStatesPubSubType;
using StatusT = orcamesh_msgs::msg::AvoidanceStatusPubSubType;

struct Missed {
  const char* topic;
};
using Input = std::variant<avoidance::VelocitySample /*odometry*/, std::pair<int, avoidance::VelocitySample> /*pref*/,
                           avoidance::RelativeStates, Missed>;

Vec3 vec(const geometry_msgs::msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }
geometry_msgs::msg::Vector3 msg_vec(const Vec3& v) {
  geometry_msgs::msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

avoidance::VelocitySample own_velocity(const nav_msgs::msg::Odometry& o) {
  const auto& q = o.pose().pose().orientation();
  const Quat q_world_body(q.w(), q.x(), q.y(), q.z());
  const auto& l = o.twist().twist().linear();
  // ROS: the twist is in the child (body) frame; the core wants world-aligned v_i.
  return {mesh::to_seconds(o.header().stamp()), q_world_body.normalized() * Vec3(l.x(), l.y(), l.z())};
}

avoidance::RelativeStates relative_states(const orcamesh_msgs::msg::RelativeStates& m) {
  avoidance::RelativeStates out;
  out.stamp_s = mesh::to_seconds(m.header().stamp());
  out.tracks.reserve(m.states().size());
  for (const auto& s : m.states()) {
    avoidance::RelativeTrack t;
    t.drone = s.other_drone();
    t.p_rel_world_m = vec(s.p_rel_world());
    t.v_rel_world_mps = vec(s.v_rel_world());
    for (int k = 0; k < 36; ++k) t.covariance(k / 6, k % 6) = s.covariance()[static_cast<std::size_t>(k)];
    t.coasting = !s.tracked();
    t.age_s = s.age_s();
    out.tracks.push_back(std::move(t));
  }
  return out;
}

std::uint8_t status_mode(const avoidance::Decision& d) {
  if (d.mode != avoidance::Mode::kAvoiding) return orcamesh_msgs::msg::AvoidanceStatus_Constants::MODE_HOVER_FAILSAFE;
  if (d.neighbors.empty()) return orcamesh_msgs::msg::AvoidanceStatus_Constants::MODE_PASSTHROUGH;
  return orcamesh_msgs::msg::AvoidanceStatus_Constants::MODE_NORMAL;
}

/// Stamp time of "now": the newest input stamp plus the steady time since it arrived.
class SampleClock {
 public:
  void saw(double stamp_s) {
    if (!latest_ || stamp_s >= *latest_) {
      latest_ = stamp_s;
      at_ = std::chrono::steady_clock::now();
    }
  }
  std::optional<double> now() const {
    if (!latest_) return std::nullopt;
    return *latest_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - at_).count();
  }

 private:
  std::optional<double> latest_;
  std::chrono::steady_clock::time_point at_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "orcamesh_avoidance: 3-D ORCA on one drone. Reads rt/<drone>/odometry, rt/<drone>/preferred_velocity, "
      "rt/<drone>/relative_states; writes rt/<drone>/cmd_velocity and rt/<drone>/avoidance/status. "
      "Parameters (ORCA ellipsoid, horizon, max speed, deadlines) come from the plain scenario file and its "
      "pipeline: section (trial K of an experiment: orcamesh_experiments EXP --write-trial K --out FILE), "
      "exactly as the in-process trial runner uses them."};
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
    if (const auto& file = mesh_options.config_file()) file->reject_unknown_keys();  // mesh: only
    const orcamesh::drone::DroneSetup setup = setup_options.load(cfg.drone);
    avoidance::AvoidanceCore core(setup.params.avoidance);
    const double period_s = setup.params.avoidance.time_step_s;

    mesh::apply_rt_priority(rt_priority, std::string("avoidance ") + cfg.drone);  // before any DDS thread exists
    mesh::Participant participant(cfg, "avoidance");
    mesh::BoundedQueue<Input> inbox(256);

    mesh::ReaderHandlers<nav_msgs::msg::Odometry> odom_h;
    odom_h.on_sample = [&](const nav_msgs::msg::Odometry& o, const mesh::SampleMeta&) { inbox.put(own_velocity(o)); };
    odom_h.events.on_deadline_missed = [&](const mesh::DeadlineMissed&) { inbox.put(Missed{"odometry"}); };
    mesh::EndpointOptions odom_opt;
    odom_opt.deadline_s = setup.params.avoidance.odometry_deadline_s;
    auto odom_reader = participant.make_reader<OdomT>(mesh::topics::odometry, mesh::QosKind::sensor,
                                                      std::move(odom_h), odom_opt);

    mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> pref_h;
    pref_h.on_sample = [&](const geometry_msgs::msg::TwistStamped& t, const mesh::SampleMeta&) {
      inbox.put(std::make_pair(0, avoidance::VelocitySample{mesh::to_seconds(t.header().stamp()), vec(t.twist().linear())}));
    };
    pref_h.events.on_deadline_missed = [&](const mesh::DeadlineMissed&) { inbox.put(Missed{"preferred_velocity"}); };
    mesh::EndpointOptions control_opt;
    control_opt.deadline_s = 0.2;  // >= the writers' 0.1 s offer (see EndpointOptions)
    auto pref_reader = participant.make_reader<TwistT>(mesh::topics::preferred_velocity, mesh::QosKind::control,
                                                       std::move(pref_h), control_opt);

    mesh::ReaderHandlers<orcamesh_msgs::msg::RelativeStates> rel_h;
    rel_h.on_sample = [&](const orcamesh_msgs::msg::RelativeStates& m, const mesh::SampleMeta&) {
      inbox.put(relative_states(m));
    };
    rel_h.events.on_deadline_missed = [&](const mesh::DeadlineMissed&) { inbox.put(Missed{"relative_states"}); };
    auto rel_reader = participant.make_reader<RelT>(mesh::topics::relative_states, mesh::QosKind::control,
                                                    std::move(rel_h), control_opt);

    auto cmd_writer = participant.make_writer<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control);
    auto status_writer = participant.make_writer<StatusT>(mesh::topics::avoidance_status, mesh::QosKind::status);
    spdlog::info("avoidance[{}]: up ({}, seed {}), ellipsoid r={} m h={} m, tau={} s, vmax={} m/s", cfg.drone,
                 setup.source, setup.scenario.seed, setup.params.avoidance.shape.radius_xy_m,
                 setup.params.avoidance.shape.half_height_m, setup.params.avoidance.time_horizon_s,
                 setup.params.avoidance.max_speed_mps);

    SampleClock clock;
    bool odometry_missing = false, preferred_missing = false, relative_missing = false;  // log once per episode
    auto last_decision = std::chrono::steady_clock::now();
    avoidance::Mode last_mode = avoidance::Mode::kHoverNoPreferred;
    const auto wait = std::chrono::duration<double>(period_s * 0.5);
    while (!stop.requested()) {
      bool decide = false;
      if (std::optional<Input> in = inbox.wait_take(wait)) {
        if (auto* odom = std::get_if<avoidance::VelocitySample>(&*in)) {
          if (core.on_odometry(*odom)) clock.saw(odom->stamp_s);
          odometry_missing = false;
        } else if (auto* pref = std::get_if<std::pair<int, avoidance::VelocitySample>>(&*in)) {
          if (core.on_preferred(pref->second)) clock.saw(pref->second.stamp_s);
          preferred_missing = false;
        } else if (auto* rel = std::get_if<avoidance::RelativeStates>(&*in)) {
          if (core.on_relative_states(*rel)) clock.saw(rel->stamp_s);
          relative_missing = false;
          decide = true;
        } else if (auto* miss = std::get_if<Missed>(&*in)) {
          const std::string topic = miss->topic;
          bool& missing = topic == "odometry" ? odometry_missing : topic == "preferred_velocity" ? preferred_missing : relative_missing;
          if (!missing) spdlog::warn("avoidance[{}]: {} deadline missed (the core hovers once it is stale)", cfg.drone, topic);
          missing = true;
          decide = true;
        }
      }
      const auto steady_now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(steady_now - last_decision).count() > kDecideAloneAfter_s) decide = true;
      const std::optional<double> now_s = clock.now();
      if (!decide || !now_s) continue;
      last_decision = steady_now;

      const avoidance::Decision d = core.update(*now_s);
      if (d.mode != last_mode) {
        spdlog::info("avoidance[{}]: mode {} -> {}", cfg.drone, avoidance::to_string(last_mode), avoidance::to_string(d.mode));
        last_mode = d.mode;
      }
      geometry_msgs::msg::TwistStamped cmd;
      cmd.header().stamp(mesh::from_seconds(d.stamp_s));
      cmd.header().frame_id("world");
      cmd.twist().linear(msg_vec(d.cmd_velocity_mps));
      cmd_writer.write(cmd);

      orcamesh_msgs::msg::AvoidanceStatus st;
      st.header(cmd.header());
      st.drone(cfg.drone);
      st.mode(status_mode(d));
      st.mode_reason(avoidance::to_string(d.mode));
      st.v_pref_world(msg_vec(d.preferred_velocity_mps));
      st.v_cmd_world(msg_vec(d.cmd_velocity_mps));
      st.feasible(d.feasible);
      st.largest_violation_mps(d.largest_violation_mps);
      for (const avoidance::NeighborStatus& n : d.neighbors) {
        orcamesh_msgs::msg::NeighbourConstraint c;
        c.other_drone(n.drone);
        c.other_tag_id(-1);
        c.u(msg_vec(n.constraint.u_mps));
        c.plane_point(msg_vec(n.constraint.plane.point_mps));
        c.plane_normal(msg_vec(n.constraint.plane.normal));
        c.active(n.constraint.active);
        c.violation_mps(n.constraint.violation_mps);
        st.neighbours().push_back(std::move(c));
      }
      status_writer.write(st);
    }
    inbox.close();
    const avoidance::Counters& c = core.counters();
    spdlog::info("avoidance[{}]: stopped; updates {}, hovers {}, infeasible {}, dropped bad {}/{}/{}/{} (odom/pref/rel/tracks), "
                 "out of order {}",
                 cfg.drone, c.updates, c.hovers, c.infeasible, c.dropped_bad_odometry, c.dropped_bad_preferred,
                 c.dropped_bad_relative, c.dropped_bad_tracks, c.dropped_out_of_order);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orcamesh_avoidance: %s\n", e.what());
    return 1;
  }
}
