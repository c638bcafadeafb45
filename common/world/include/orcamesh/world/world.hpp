#pragma once
// The simulated physical world: N quadrotors, their sensors, motion capture and collisions.
// Deterministic for a scenario's seed and a given sequence of calls. No DDS, no wall clock:
// time is the world's own (t = k / physics_rate_hz after k integration steps).
//
// Vehicle model (per drone, integrated at physics_rate_hz with semi-implicit Euler):
//   The on-board controller (the AR.Drone's own firmware) receives a velocity command v* in
//   world-aligned axes *with the drone's own heading estimate* (yaw_est = yaw + yaw_bias), as
//   every other core uses, and its own velocity estimate (the downward camera's, biased):
//     v*_h   = Rz(-yaw_est) v*_xy,   v_est_h = (1+s) Rz(-yaw) v_xy + b     (heading frame)
//     a_des  = k_v (v*_h - v_est_h) + drag * v*_h                           (drag feed-forward)
//     pitch* = atan(a_des_x / g),  roll* = -atan(a_des_y / g),  each clamped to +-tilt_max
//     roll, pitch -> roll*, pitch*  first order with attitude_time_constant_s
//     thrust T per unit mass holds the vertical-speed loop: T cos(roll) cos(pitch) = g + (vz* - vz)/tau_z
//     a = T * R e_z - g e_z - drag * (v - w)_xy,   w = Ornstein-Uhlenbeck gust
//   Yaw is held at its start value unless the drone is given yaw-rate commands
//   (set_yaw_rate_command, the yaw-rate loop of yaw.hpp). The ground (z = 0) stops descent. Commands whose stamp is
//   more than command_timeout_s from the world time, either way (or none yet), mean hover: v* = 0.
//   Actuation: a command (velocity or yaw rate) stamped t takes effect at the physics step nearest t +
//   actuation_delay_s (a fixed link and latch latency), or at the next step when it arrives
//   later (counted late). So the vehicle's response does not depend on how long the delivery
//   took within that budget: the in-process runner and the mesh fly the same flight.
//   Collisions do not change the motion (no contact forces); they are reported.
//
// Sensors (sample n >= 1 appears at the physics step that reaches n / rate, stamped with that
// step's time; with the default rates every tick falls exactly on a physics step):
//   odometry at odometry.rate_hz per drone, motion capture at mocap.rate_hz, camera frames of
//   each camera c of the rig (rig.hpp; the forward camera alone by default) at its rate_hz
//   (the caller renders on demand when step() reports a frame tick).

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "orcamesh/geometry/geometry.hpp"
#include "orcamesh/world/camera.hpp"
#include "orcamesh/world/scenario.hpp"

namespace orcamesh::world {

/// True state of one drone.
struct DroneTruth {
  Vec3 p_world_m{0.0, 0.0, 0.0};
  Vec3 v_world_mps{0.0, 0.0, 0.0};
  Quat q_world_body = Quat::Identity();
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  /// Body rates (rad/s, body axes) from the roll/pitch rates of the last physics step (the
  /// small-angle relation) and the yaw rate of the yaw-rate loop.
  Vec3 omega_body_radps{0.0, 0.0, 0.0};
  Vec3 wind_world_mps{0.0, 0.0, 0.0};
  bool hovering = true;  ///< true while the command is missing or timed out
};

/// One motion-capture frame: every drone's pose and velocity (index = drone index).
struct MocapFrame {
  double stamp_s = 0.0;
  std::uint64_t seq = 0;  ///< 0 before the first frame
  struct Body {
    Vec3 p_world_m{0.0, 0.0, 0.0};
    Vec3 v_world_mps{0.0, 0.0, 0.0};
    Quat q_world_body = Quat::Identity();
    Vec3 omega_body_radps{0.0, 0.0, 0.0};
  };
  std::vector<Body> bodies;
};

/// On-board odometry of one drone, as the AR.Drone's navdata gives it.
struct OdometrySample {
  double stamp_s = 0.0;
  std::uint64_t seq = 0;  ///< 0 before the first sample
  /// Velocity in the heading frame (x forward, y left, z up; yawed body axes, level).
  Vec3 v_heading_mps{0.0, 0.0, 0.0};
  /// The same velocity in world-aligned axes with the drone's own yaw estimate:
  /// Rz(yaw_est) v_heading. This is what the estimator and avoidance use.
  Vec3 v_world_est_mps{0.0, 0.0, 0.0};
  /// The same velocity in body axes (x forward, y left, z up): R(q_world_body_est)^T
  /// v_world_est, as nav_msgs/Odometry's twist (child frame) carries it.
  Vec3 v_body_mps{0.0, 0.0, 0.0};
  /// Attitude estimate (roll/pitch noisy, yaw with a drifting bias).
  Quat q_world_body_est = Quat::Identity();
  /// Dead-reckoned position: v_world_est integrated from the first sample (origin = where
  /// odometry started). Drifts; never use it for avoidance.
  Vec3 p_odom_m{0.0, 0.0, 0.0};
  double altitude_m = 0.0;
};

/// One contact episode of two drones' contact ellipsoids.
struct CollisionEvent {
  std::size_t a = 0;
  std::size_t b = 0;
  double start_s = 0.0;
  double end_s = -1.0;             ///< < 0 while still in contact
  /// Penetration along the centre line: |d| (1/n - 1) where n is the normalised distance of
  /// the centre offset d in the Minkowski sum of the two ellipsoids (m).
  double max_depth_m = 0.0;
  double max_depth_time_s = 0.0;
};

/// What a step() crossed.
struct StepReport {
  int odometry_ticks = 0;  ///< new odometry samples (per drone)
  int mocap_ticks = 0;
  int camera_ticks = 0;    ///< (drone, camera) frames due (see World::camera_due): render them now (stamp = time())
  int new_collisions = 0;
};

/// Outcome of set_command().
enum class CommandOutcome {
  accepted,
  rejected_non_finite,
  rejected_bad_index,
  rejected_future_stamp,  ///< stamped more than command_timeout_s after time()
  rejected_out_of_order,  ///< stamped before a command already taken for this drone
};

class World {
 public:
  /// Validates the scenario (std::invalid_argument naming the field) and places the drones
  /// at their start poses, hovering.
  explicit World(Scenario scenario);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  const Scenario& scenario() const { return scenario_; }
  std::size_t size() const { return truth_.size(); }
  const std::string& name(std::size_t i) const { return scenario_.drones.at(i).name; }
  /// Index of a drone by name; throws std::out_of_range.
  std::size_t index_of(const std::string& name) const { return scenario_.index_of(name); }
  /// World time (s).
  double time() const { return static_cast<double>(step_count_) / scenario_.physics_rate_hz; }

  /// Advances truth by dt_s >= 0 (finite; else std::invalid_argument), in whole physics
  /// steps (a remainder is carried to the next call).
  StepReport step(double dt_s);

  /// Velocity command for drone i (world-aligned axes with the drone's heading estimate),
  /// measured at stamp_s (its age |time() - stamp_s| is judged against command_timeout_s).
  /// It takes effect at the step nearest stamp_s + actuation_delay_s (the next step if that
  /// has passed: counted in late_commands); until then the previous command stands. Commands
  /// for the same step take effect in the order given (the last one wins). Non-finite
  /// commands, commands stamped more than command_timeout_s in the future (a clock that is
  /// not the world's) and commands stamped before one already taken are counted and dropped.
  CommandOutcome set_command(std::size_t i, double stamp_s, const Vec3& v_cmd_world_mps);
  std::uint64_t rejected_commands() const { return rejected_commands_; }
  /// Accepted commands that arrived after their actuation time (stamp + actuation_delay_s).
  std::uint64_t late_commands() const { return late_commands_; }

  /// Yaw-rate command for drone i (rad/s, about world z), measured at stamp_s. Taken exactly
  /// as a velocity command (set_command): it reaches the yaw-rate loop (yaw.hpp) at the step
  /// nearest stamp_s + actuation_delay_s (late ones at the next step, counted in
  /// late_yaw_rate_commands), the loop ages it against command_timeout_s, and non-finite, future
  /// (beyond command_timeout_s) and out-of-order commands are counted (rejected_yaw_rate_commands)
  /// and dropped. The two channels are judged and counted apart: a yaw rate never refuses a
  /// velocity or back, and a twist carrying both counts once in each channel's counters, so
  /// late_commands means the same with active yaw or without. Until the first one takes effect,
  /// drone i's yaw is held.
  CommandOutcome set_yaw_rate_command(std::size_t i, double stamp_s, double yaw_rate_radps);
  std::uint64_t rejected_yaw_rate_commands() const { return rejected_yaw_rate_commands_; }
  std::uint64_t late_yaw_rate_commands() const { return late_yaw_rate_commands_; }

  /// The rig every drone carries (rig_of(scenario()); camera 0 first).
  const std::vector<RigCamera>& rig() const { return rig_; }
  /// Whether camera c of drone i fell due in the last step() call (render it now). All
  /// drones together when every camera_phase is the same.
  bool camera_due(std::size_t i, std::size_t c = 0) const { return camera_due_.at(i * rig_.size() + rig_index(c)) != 0; }
  /// Renders camera c of drone i at the current time into out (CV_8UC1). Returns the stamp
  /// (time()).
  double render_camera(std::size_t i, std::size_t c, cv::Mat& out_gray);
  double render_camera(std::size_t i, cv::Mat& out_gray) { return render_camera(i, 0, out_gray); }
  const CameraIntrinsics& camera_intrinsics(std::size_t c = 0) const;
  /// Pose of camera c of drone i now (for tests and visualisation).
  CameraPose camera_pose_of(std::size_t i, std::size_t c = 0) const;
  /// Heading error (rad) the indoor magnetic distortion gives an on-board estimate at this
  /// true position (OdometryParams::magnetic_heading_error_rad); 0 when that is 0.
  double magnetic_heading_error(const Vec3& p_world_m) const;
  /// Veiling-glare fraction of camera c of drone i for this trial (CameraParams::backlit_*,
  /// drawn per camera), 0 if that camera is not back-lit.
  double camera_glare(std::size_t i, std::size_t c = 0) const;
  const Renderer& renderer(std::size_t c = 0) const;

  /// Latest odometry of drone i (seq 0 before the first tick).
  const OdometrySample& odometry(std::size_t i) const { return odometry_.at(i); }
  /// Latest motion-capture frame.
  const MocapFrame& mocap() const { return mocap_; }
  /// Truth now (index = drone index).
  const std::vector<DroneTruth>& truth() const { return truth_; }
  /// Every contact episode so far, in order of start.
  const std::vector<CollisionEvent>& collisions() const { return collisions_; }

 private:
  struct Vehicle;
  void physics_step(double h);
  void take_due_commands(double h);
  template <class Taken>
  // Counts a refusal or a late arrival in the channel's counters (world.cpp).
  static CommandOutcome counted(const Taken& taken, std::uint64_t& rejected, std::uint64_t& late);
  void yaw_step(double h);
  void init_cameras();
  void init_renderers(const std::vector<int>& tag_ids);
  std::size_t rig_index(std::size_t c) const;
  void sample_odometry();
  void sample_mocap();
  void check_collisions();

  Scenario scenario_;
  std::vector<DroneTruth> truth_;
  std::vector<Vehicle> vehicles_;
  std::vector<OdometrySample> odometry_;
  MocapFrame mocap_;
  std::vector<CollisionEvent> collisions_;
  std::vector<long> open_collision_;  // per pair: index into collisions_ or -1
  std::vector<RigCamera> rig_;
  std::vector<std::shared_ptr<const Renderer>> renderers_;  // per rig camera; equal geometries share one
  // Per drone and rig camera, at index i * rig_.size() + c:
  std::vector<std::mt19937_64> camera_rngs_;
  std::mt19937_64 mocap_rng_;
  double magnetic_phase_x_ = 0.0;
  double magnetic_phase_y_ = 0.0;
  std::uint64_t step_count_ = 0;
  double pending_s_ = 0.0;
  // Index of the next tick of each sensor: tick n is due at n / rate, n >= 1.
  std::uint64_t odometry_ticks_ = 1;
  std::uint64_t mocap_ticks_ = 1;
  std::vector<std::uint64_t> camera_ticks_;
  std::vector<char> camera_due_;             // set by the last step()
  std::vector<double> camera_glare_;         // camera 0's is the vehicle's (drawn with its errors)
  std::vector<YawLoop> yaw_loops_;           // per drone
  std::uint64_t rejected_commands_ = 0;
  std::uint64_t late_commands_ = 0;
  std::uint64_t rejected_yaw_rate_commands_ = 0;
  std::uint64_t late_yaw_rate_commands_ = 0;
};

/// A seed for stream `stream` of a scenario seed (splitmix64 of both).
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream);

}  // namespace orcamesh::world
