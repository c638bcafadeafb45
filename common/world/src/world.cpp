#include "orcamesh/world/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "delayed_commands.hpp"

namespace orcamesh::world {

namespace {

// Streams of randomness derived from the scenario seed (one per purpose and drone).
enum Stream : std::uint64_t { kGust = 1, kOdometry = 2, kCamera = 3, kMocap = 4, kNoiseTable = 5, kVehicle = 6, kRoom = 7 };

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// One Ornstein-Uhlenbeck step, exact discretisation: stationary sigma, correlation time tau.
double ou_step(double x, double sigma, double tau, double h, std::mt19937_64& rng) {
  if (sigma <= 0.0) return 0.0;
  const double a = std::exp(-h / tau);
  std::normal_distribution<double> n(0.0, 1.0);
  return a * x + sigma * std::sqrt(1.0 - a * a) * n(rng);
}

Eigen::Vector2d rot2(double yaw, const Eigen::Vector2d& v) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

std::size_t pair_index(std::size_t a, std::size_t b, std::size_t n) { return a * n + b; }

}  // namespace

std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  return splitmix64(splitmix64(seed) ^ splitmix64(stream * 0x100000001B3ull + 0x51));
}

struct World::Vehicle {
  Vec3 v_cmd{0.0, 0.0, 0.0};  // in effect
  double cmd_stamp_s = 0.0;
  bool has_cmd = false;
  detail::DelayedCommands<Vec3> velocity_cmds;   // taken, not yet in effect
  detail::DelayedCommands<double> yaw_rate_cmds;  // taken, not yet handed to the yaw-rate loop
  double roll_set = 0.0;
  double pitch_set = 0.0;
  // On-board estimate errors.
  Eigen::Vector2d velocity_bias{0.0, 0.0};
  double velocity_scale = 0.0;
  double yaw_bias = 0.0;
  double glare = 0.0;  // veiling-glare fraction of this drone's camera for the trial, [0, 1]
  std::mt19937_64 gust_rng;
  std::mt19937_64 odometry_rng;
};

World::World(Scenario scenario) : scenario_(std::move(scenario)) {
  scenario_.validate();
  const std::size_t n = scenario_.drones.size();
  truth_.resize(n);
  vehicles_.resize(n);
  odometry_.resize(n);
  mocap_.bodies.resize(n);
  open_collision_.assign(n * n, -1);
  std::vector<int> tag_ids;
  for (std::size_t i = 0; i < n; ++i) {
    const DroneSpec& d = scenario_.drones[i];
    DroneTruth& t = truth_[i];
    t.p_world_m = d.start_position_m;
    t.yaw_rad = d.start_yaw_rad;
    t.q_world_body = geometry::quaternion_from_rpy(0.0, 0.0, t.yaw_rad);
    Vehicle& v = vehicles_[i];
    v.gust_rng.seed(derive_seed(scenario_.seed, kGust * 1000 + i));
    v.odometry_rng.seed(derive_seed(scenario_.seed, kOdometry * 1000 + i));
    std::mt19937_64 init(derive_seed(scenario_.seed, kVehicle * 1000 + i));
    std::normal_distribution<double> g(0.0, 1.0);
    const OdometryParams& o = scenario_.odometry;
    v.velocity_bias = {o.velocity_bias_sigma_mps * g(init), o.velocity_bias_sigma_mps * g(init)};
    v.velocity_scale = o.velocity_scale_sigma * g(init);
    v.yaw_bias = o.yaw_bias_sigma_rad * g(init);
    const GustParams& gp = scenario_.gusts;
    t.wind_world_mps = Vec3(gp.sigma_mps * g(init), gp.sigma_mps * g(init), 0.0);
    // Drawn after every older draw, so that the older draws keep their values.
    const CameraParams& c = scenario_.camera;
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const bool backlit = u01(init) < c.backlit_probability;
    const double glare = c.backlit_glare_min + (c.backlit_glare_max - c.backlit_glare_min) * u01(init);
    v.glare = backlit ? glare : 0.0;
    for (const TagSpec& tag : d.tags) tag_ids.push_back(tag.id);
  }
  init_cameras();
  mocap_rng_.seed(derive_seed(scenario_.seed, kMocap));
  {
    std::mt19937_64 room(derive_seed(scenario_.seed, kRoom));
    std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
    magnetic_phase_x_ = phase(room);
    magnetic_phase_y_ = phase(room);
  }
  init_renderers(tag_ids);
}

// Camera 0 of every drone keeps the streams of the single-camera world; each further camera of
// the rig has streams of its own (kRigStream apart), so adding a camera changes no draw of the
// cameras before it.
namespace {
constexpr std::uint64_t kRigStream = 1000000;
}

void World::init_cameras() {
  rig_ = rig_of(scenario_);
  const std::size_t n = truth_.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < rig_.size(); ++c) {
      camera_rngs_.emplace_back(derive_seed(scenario_.seed, kCamera * 1000 + i + kRigStream * c));
      camera_ticks_.push_back(1);
      camera_due_.push_back(0);
      double glare = vehicles_[i].glare;
      if (c > 0) {
        std::mt19937_64 draw(derive_seed(scenario_.seed, kVehicle * 1000 + i + kRigStream * c));
        const CameraParams& p = scenario_.camera;
        std::uniform_real_distribution<double> u01(0.0, 1.0);
        const bool backlit = u01(draw) < p.backlit_probability;
        glare = backlit ? p.backlit_glare_min + (p.backlit_glare_max - p.backlit_glare_min) * u01(draw) : 0.0;
      }
      camera_glare_.push_back(glare);
    }
  }
  yaw_loops_.resize(n);
}

void World::init_renderers(const std::vector<int>& tag_ids) {
  for (std::size_t c = 0; c < rig_.size(); ++c) {
    std::shared_ptr<const Renderer> r;
    for (std::size_t k = 0; k < c && !r; ++k) {
      const RigCamera& a = rig_[k];
      const RigCamera& b = rig_[c];
      if (a.width_px == b.width_px && a.height_px == b.height_px && a.hfov_deg == b.hfov_deg) r = renderers_[k];
    }
    if (!r) {
      const std::uint64_t stream = c == 0 ? kNoiseTable : kNoiseTable + kRigStream * c;
      r = std::make_shared<const Renderer>(rig_[c].params(scenario_.camera), scenario_.body, tag_ids,
                                           derive_seed(scenario_.seed, stream));
    }
    renderers_.push_back(std::move(r));
  }
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

const CameraIntrinsics& World::camera_intrinsics(std::size_t c) const { return renderers_.at(c)->intrinsics(); }
const Renderer& World::renderer(std::size_t c) const { return *renderers_.at(c); }

template <class Taken>
CommandOutcome World::counted(const Taken& taken, std::uint64_t& rejected, std::uint64_t& late) {
  if (taken.outcome != CommandOutcome::accepted) ++rejected;
  if (taken.late) ++late;
  return taken.outcome;
}

CommandOutcome World::set_command(std::size_t i, double stamp_s, const Vec3& v_cmd_world_mps) {
  if (i >= vehicles_.size()) {
    ++rejected_commands_;
    return CommandOutcome::rejected_bad_index;
  }
  return counted(vehicles_[i].velocity_cmds.take(stamp_s, v_cmd_world_mps, v_cmd_world_mps.allFinite(), time(),
                                                 scenario_.dynamics, 1.0 / scenario_.physics_rate_hz),
                 rejected_commands_, late_commands_);
}

CommandOutcome World::set_yaw_rate_command(std::size_t i, double stamp_s, double yaw_rate_radps) {
  if (i >= vehicles_.size()) {
    ++rejected_yaw_rate_commands_;
    return CommandOutcome::rejected_bad_index;
  }
  return counted(vehicles_[i].yaw_rate_cmds.take(stamp_s, yaw_rate_radps, std::isfinite(yaw_rate_radps), time(),
                                                 scenario_.dynamics, 1.0 / scenario_.physics_rate_hz),
                 rejected_yaw_rate_commands_, late_yaw_rate_commands_);
}

void World::yaw_step(double h) {
  for (std::size_t i = 0; i < yaw_loops_.size(); ++i) {
    if (!yaw_loops_[i].engaged()) continue;
    DroneTruth& s = truth_[i];
    s.omega_body_radps.z() =
        yaw_loops_[i].step(scenario_.yaw, scenario_.dynamics.command_timeout_s, time(), h, s.yaw_rad);
    s.q_world_body = geometry::quaternion_from_rpy(s.roll_rad, s.pitch_rad, s.yaw_rad);
  }
}

void World::take_due_commands(double h) {
  const double delay_s = scenario_.dynamics.actuation_delay_s;
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    Vehicle& v = vehicles_[i];
    v.velocity_cmds.release_due(time(), delay_s, h, [&v](double stamp_s, const Vec3& cmd) {
      v.v_cmd = cmd;
      v.cmd_stamp_s = stamp_s;
      v.has_cmd = true;
    });
    v.yaw_rate_cmds.release_due(time(), delay_s, h, [this, i](double stamp_s, double rate_radps) {
      yaw_loops_[i].command(stamp_s, rate_radps);
    });
  }
}

StepReport World::step(double dt_s) {
  if (!std::isfinite(dt_s) || dt_s < 0.0) throw std::invalid_argument("World::step: dt_s must be finite and >= 0");
  StepReport report;
  std::fill(camera_due_.begin(), camera_due_.end(), 0);
  const double rate = scenario_.physics_rate_hz;
  const double h = 1.0 / rate;
  pending_s_ += dt_s;
  const std::size_t collisions_before = collisions_.size();
  while (pending_s_ >= h * (1.0 - 1e-9)) {
    pending_s_ -= h;
    take_due_commands(h);
    physics_step(h);
    yaw_step(h);
    ++step_count_;
    check_collisions();
    const double t = time();
    // A sensor's tick n is due at n / rate; it fires at the first physics step at or after it.
    auto due = [&](std::uint64_t& ticks, double sensor_rate) {
      if (t + 1e-9 >= static_cast<double>(ticks) / sensor_rate) {
        ++ticks;
        return true;
      }
      return false;
    };
    if (due(odometry_ticks_, scenario_.odometry.rate_hz)) {
      sample_odometry();
      ++report.odometry_ticks;
    }
    if (due(mocap_ticks_, scenario_.mocap.rate_hz)) {
      sample_mocap();
      ++report.mocap_ticks;
    }
    for (std::size_t k = 0; k < camera_ticks_.size(); ++k) {
      // Frame n of camera c of drone i is due at (n + phase_i) / rate_c.
      const double phase = scenario_.drones[k / rig_.size()].camera_phase;
      if (t + 1e-9 >= (static_cast<double>(camera_ticks_[k]) + phase) / rig_[k % rig_.size()].rate_hz) {
        ++camera_ticks_[k];
        if (!camera_due_[k]) ++report.camera_ticks;
        camera_due_[k] = 1;
      }
    }
  }
  if (pending_s_ < 0.0) pending_s_ = 0.0;
  report.new_collisions = static_cast<int>(collisions_.size() - collisions_before);
  return report;
}

void World::physics_step(double h) {
  const DynamicsParams& d = scenario_.dynamics;
  const GustParams& gp = scenario_.gusts;
  const OdometryParams& o = scenario_.odometry;
  const double t_now = time();
  const double g = d.gravity_mps2;
  const double att_alpha = 1.0 - std::exp(-h / d.attitude_time_constant_s);
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    Vehicle& v = vehicles_[i];
    DroneTruth& s = truth_[i];
    // Slow processes: gust, odometry bias, yaw-estimate bias.
    s.wind_world_mps.x() = ou_step(s.wind_world_mps.x(), gp.sigma_mps, gp.correlation_time_s, h, v.gust_rng);
    s.wind_world_mps.y() = ou_step(s.wind_world_mps.y(), gp.sigma_mps, gp.correlation_time_s, h, v.gust_rng);
    v.velocity_bias.x() = ou_step(v.velocity_bias.x(), o.velocity_bias_sigma_mps, o.velocity_bias_time_s, h, v.gust_rng);
    v.velocity_bias.y() = ou_step(v.velocity_bias.y(), o.velocity_bias_sigma_mps, o.velocity_bias_time_s, h, v.gust_rng);
    v.yaw_bias = ou_step(v.yaw_bias, o.yaw_bias_sigma_rad, o.yaw_bias_time_s, h, v.gust_rng);

    // Command, or hover when it is missing or stale.
    s.hovering = !v.has_cmd || std::abs(t_now - v.cmd_stamp_s) > d.command_timeout_s;
    Vec3 cmd = s.hovering ? Vec3::Zero() : v.v_cmd;
    const double speed_xy = std::hypot(cmd.x(), cmd.y());
    if (speed_xy > d.max_speed_mps) {
      cmd.x() *= d.max_speed_mps / speed_xy;
      cmd.y() *= d.max_speed_mps / speed_xy;
    }
    cmd.z() = std::clamp(cmd.z(), -d.vz_max_mps, d.vz_max_mps);

    // On-board velocity loop in the heading frame, on the drone's own (biased) estimates.
    const double yaw_est = s.yaw_rad + v.yaw_bias + magnetic_heading_error(s.p_world_m);
    const Eigen::Vector2d cmd_h = rot2(-yaw_est, Eigen::Vector2d(cmd.x(), cmd.y()));
    const Eigen::Vector2d vel_h_est =
        (1.0 + v.velocity_scale) * rot2(-s.yaw_rad, Eigen::Vector2d(s.v_world_mps.x(), s.v_world_mps.y())) +
        v.velocity_bias;
    const Eigen::Vector2d a_des = d.velocity_gain_per_s * (cmd_h - vel_h_est) + d.drag_per_s * cmd_h;
    v.pitch_set = std::clamp(std::atan(a_des.x() / g), -d.tilt_max_rad, d.tilt_max_rad);
    v.roll_set = std::clamp(-std::atan(a_des.y() / g), -d.tilt_max_rad, d.tilt_max_rad);
    const double d_roll = (v.roll_set - s.roll_rad) * att_alpha;
    const double d_pitch = (v.pitch_set - s.pitch_rad) * att_alpha;
    s.roll_rad += d_roll;
    s.pitch_rad += d_pitch;
    s.omega_body_radps = Vec3(d_roll / h, d_pitch / h, 0.0);
    s.q_world_body = geometry::quaternion_from_rpy(s.roll_rad, s.pitch_rad, s.yaw_rad);

    // Thrust from the vertical-speed loop, then Newton.
    const double az_des = (cmd.z() - s.v_world_mps.z()) / d.vertical_time_constant_s;
    const Vec3 b3 = s.q_world_body * Vec3::UnitZ();
    const double thrust = std::max(0.0, (g + az_des) / std::max(0.2, b3.z()));
    Vec3 a = thrust * b3 - Vec3(0.0, 0.0, g);
    a.x() -= d.drag_per_s * (s.v_world_mps.x() - s.wind_world_mps.x());
    a.y() -= d.drag_per_s * (s.v_world_mps.y() - s.wind_world_mps.y());
    s.v_world_mps += a * h;
    s.p_world_m += s.v_world_mps * h;
    if (s.p_world_m.z() < 0.0) {
      s.p_world_m.z() = 0.0;
      s.v_world_mps.z() = std::max(0.0, s.v_world_mps.z());
    }
  }
}

void World::sample_odometry() {
  const OdometryParams& o = scenario_.odometry;
  const double t = time();
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    Vehicle& v = vehicles_[i];
    const DroneTruth& s = truth_[i];
    std::normal_distribution<double> n(0.0, 1.0);
    OdometrySample& out = odometry_[i];
    const Eigen::Vector2d vh =
        (1.0 + v.velocity_scale) * rot2(-s.yaw_rad, Eigen::Vector2d(s.v_world_mps.x(), s.v_world_mps.y())) +
        v.velocity_bias + Eigen::Vector2d(o.velocity_noise_mps * n(v.odometry_rng), o.velocity_noise_mps * n(v.odometry_rng));
    const double vz = s.v_world_mps.z() + o.vertical_noise_mps * n(v.odometry_rng);
    const double roll = s.roll_rad + o.attitude_noise_rad * n(v.odometry_rng);
    const double pitch = s.pitch_rad + o.attitude_noise_rad * n(v.odometry_rng);
    const double yaw = s.yaw_rad + v.yaw_bias + magnetic_heading_error(s.p_world_m) +
                       o.attitude_noise_rad * n(v.odometry_rng);
    const double dt = out.seq == 0 ? 0.0 : t - out.stamp_s;
    out.stamp_s = t;
    ++out.seq;
    out.v_heading_mps = Vec3(vh.x(), vh.y(), vz);
    const Eigen::Vector2d vw = rot2(yaw, vh);
    out.v_world_est_mps = Vec3(vw.x(), vw.y(), vz);
    out.q_world_body_est = geometry::quaternion_from_rpy(roll, pitch, yaw);
    out.v_body_mps = out.q_world_body_est.conjugate() * out.v_world_est_mps;
    out.p_odom_m += out.v_world_est_mps * dt;
    out.altitude_m = s.p_world_m.z() + o.altitude_noise_m * n(v.odometry_rng);
  }
}

void World::sample_mocap() {
  const MocapParams& m = scenario_.mocap;
  std::normal_distribution<double> n(0.0, 1.0);
  mocap_.stamp_s = time();
  ++mocap_.seq;
  for (std::size_t i = 0; i < truth_.size(); ++i) {
    MocapFrame::Body& b = mocap_.bodies[i];
    b.p_world_m = truth_[i].p_world_m;
    b.v_world_mps = truth_[i].v_world_mps;
    b.q_world_body = truth_[i].q_world_body;
    b.omega_body_radps = truth_[i].omega_body_radps;
    if (m.position_noise_m > 0.0) b.p_world_m += m.position_noise_m * Vec3(n(mocap_rng_), n(mocap_rng_), n(mocap_rng_));
    if (m.velocity_noise_mps > 0.0) {
      b.v_world_mps += m.velocity_noise_mps * Vec3(n(mocap_rng_), n(mocap_rng_), n(mocap_rng_));
    }
  }
}

void World::check_collisions() {
  const std::size_t n = truth_.size();
  const geometry::Ellipsoid sum = geometry::minkowski_bound(scenario_.body.contact, scenario_.body.contact);
  const double t = time();
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      const Vec3 d = truth_[b].p_world_m - truth_[a].p_world_m;
      const double nd = geometry::normalized_distance(d, sum);
      long& open = open_collision_[pair_index(a, b, n)];
      if (nd < 1.0) {
        const double depth = nd > 1e-12 ? d.norm() * (1.0 / nd - 1.0) : sum.half_height_m;
        if (open < 0) {
          CollisionEvent e;
          e.a = a;
          e.b = b;
          e.start_s = t;
          e.max_depth_m = depth;
          e.max_depth_time_s = t;
          collisions_.push_back(e);
          open = static_cast<long>(collisions_.size() - 1);
        } else if (depth > collisions_[open].max_depth_m) {
          collisions_[open].max_depth_m = depth;
          collisions_[open].max_depth_time_s = t;
        }
      } else if (open >= 0) {
        collisions_[open].end_s = t;
        open = -1;
      }
    }
  }
}

double World::magnetic_heading_error(const Vec3& p_world_m) const {
  const OdometryParams& o = scenario_.odometry;
  if (o.magnetic_heading_error_rad <= 0.0) return 0.0;
  const double k = 2.0 * M_PI / o.magnetic_wavelength_m;
  return o.magnetic_heading_error_rad *
         (std::sin(k * p_world_m.x() + magnetic_phase_x_) + std::sin(k * p_world_m.y() + magnetic_phase_y_)) /
         std::sqrt(2.0);
}

double World::camera_glare(std::size_t i, std::size_t c) const {
  return camera_glare_.at(i * rig_.size() + rig_index(c));
}

std::size_t World::rig_index(std::size_t c) const {
  if (c >= rig_.size()) throw std::out_of_range("World: no camera " + std::to_string(c) + " in the rig");
  return c;
}

CameraPose World::camera_pose_of(std::size_t i, std::size_t c) const {
  const DroneTruth& s = truth_.at(i);
  return camera_pose(s.p_world_m, s.q_world_body, s.v_world_mps, rig_.at(c));
}

double World::render_camera(std::size_t i, std::size_t c, cv::Mat& out_gray) {
  const CameraPose pose = camera_pose_of(i, c);
  std::vector<RenderTarget> targets;
  targets.reserve(truth_.size());
  for (std::size_t j = 0; j < truth_.size(); ++j) {
    if (j == i) continue;
    RenderTarget t;
    t.p_world_m = truth_[j].p_world_m;
    t.q_world_body = truth_[j].q_world_body;
    t.v_world_mps = truth_[j].v_world_mps;
    t.tag_size_m = scenario_.drones[j].tag_size_m;
    t.tags = &scenario_.drones[j].tags;
    targets.push_back(t);
  }
  renderers_[c]->render(pose, targets, camera_rngs_[i * rig_.size() + c], out_gray);
  const double g = camera_glare(i, c);
  if (g > 0.0) {
    // Veiling glare of a back-lit scene: stray light adds a uniform level and the exposure
    // control scales the rest down, so the image keeps its range but loses contrast.
    out_gray.convertTo(out_gray, CV_8UC1, 1.0 - g, 255.0 * g);
  }
  return time();
}

}  // namespace orcamesh::world
