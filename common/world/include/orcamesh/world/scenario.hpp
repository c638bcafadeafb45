#pragma once
// Every parameter of the simulated world, with the paper's and the AR.Drone 2.0's values as
// defaults, and the scenario file that names them.
//
// Sources of the defaults (each is also an assumption; all are scenario keys):
//  - Paper (Conroy et al., "3-D Reciprocal Collision Avoidance on Physical Quadrotor
//    Helicopters with On-Board Sensing for Relative Positioning"): AR.Drone 2.0, forward camera
//    at 30 Hz, downward-camera velocity at 60 Hz, flights about 2 m above the ground, head-on
//    along the world x axis, human operators with joysticks, one tag per drone sized for
//    distance-from-size.
//  - AR.Drone 2.0 (project design and issue; Parrot's data and SDK): front camera streamed at
//    640x360 (H.264) with about 92 deg field of view, taken here as the horizontal FOV (the
//    paper gives no figure); SDK defaults euler_angle_max 0.21 rad (12 deg) and
//    control_vz_max 0.7 m/s.
//  - Closed-loop identification of the AR.Drone (Engel, Sturm, Cremers, "Camera-Based
//    Navigation of a Low-Cost Quadrocopter", IROS 2012; constants of their tum_ardrone
//    prediction model): attitude follows its set point with a rate of about 10 1/s
//    (time constant 0.1 s); horizontal velocity decays with a linear drag of about 0.58 1/s
//    and accelerates with about g*sin(tilt); vertical speed follows its command at about
//    1.4 1/s (time constant ~0.7 s).
//  - Own assumptions (documented where they are declared): the on-board velocity loop gain,
//    gust strength, odometry noise and bias, the body geometry and the contact ellipsoid.

#include <cstdint>
#include <string>
#include <vector>

#include "orcamesh/geometry/geometry.hpp"
#include "orcamesh/world/rig.hpp"
#include "orcamesh/world/yaw.hpp"

namespace orcamesh::config {
class Node;
}

namespace orcamesh::world {

using geometry::Vec3;

/// Closed-loop vehicle model: the on-board controller tracks a commanded velocity by tilting.
struct DynamicsParams {
  /// Largest roll and pitch set point (rad), (0, 0.6]. AR.Drone SDK euler_angle_max default.
  double tilt_max_rad = 0.21;
  /// First-order time constant of roll/pitch towards their set points (s), (0, 1]. Engel 2012.
  double attitude_time_constant_s = 0.1;
  /// Linear horizontal drag on the air-relative velocity (1/s), [0, 5]. Engel 2012 (c1).
  double drag_per_s = 0.58;
  /// Proportional gain of the on-board horizontal velocity loop (1/s), (0, 20]. Assumption:
  /// with the drag feed-forward this gives a velocity time constant of about 0.5 s, plus the
  /// attitude lag and the tilt limit (about 2 m/s^2 at 12 deg).
  double velocity_gain_per_s = 1.4;
  /// Time constant of the vertical-speed loop (s), (0, 5]. Engel 2012 (c7 = 1.4 1/s).
  double vertical_time_constant_s = 0.7;
  /// Largest vertical-speed command (m/s), (0, 5]. AR.Drone SDK control_vz_max default.
  double vz_max_mps = 0.7;
  /// Largest horizontal-speed command (m/s), (0, 10]; faster commands are scaled down.
  double max_speed_mps = 3.0;
  /// A vehicle whose last command is older than this hovers (zero velocity command) (s),
  /// (0, 10]. Assumption: the flight controller's command watchdog.
  double command_timeout_s = 0.5;
  /// Fixed latency from a command's stamp (the image it answers) to the step it takes effect
  /// (s), [0, 0.25]: the command link and the flight controller's input latch. A command
  /// takes effect at the physics step nearest stamp + actuation_delay_s, or at the next step
  /// if it arrives after that (counted late). Assumption: 10 ms, above the mesh's control-path
  /// latency on one host (image stamp -> command at the vehicle, p99 7 ms for two drones), so
  /// that how long the delivery took, within that budget, changes nothing in the flight.
  double actuation_delay_s = 0.01;
  /// Gravity (m/s^2), [1, 20].
  double gravity_mps2 = 9.81;
  void validate() const;
};

/// Horizontal gusts: an Ornstein-Uhlenbeck wind velocity per vehicle, acting through drag.
struct GustParams {
  /// Stationary standard deviation of each horizontal wind component (m/s), [0, 5].
  /// Assumption: indoor air moved by the vehicles' own rotors, 0.1 m/s.
  double sigma_mps = 0.1;
  /// Correlation time (s), (0, 100].
  double correlation_time_s = 2.0;
  void validate() const;
};

/// What each drone looks like and what touches. The renderer draws a cube carrying one tag
/// panel (white margin + tag) on each side face, on top of a flat dark rotor frame.
struct BodyParams {
  /// Contact (physical) ellipsoid for collisions, separate from the larger ORCA ellipsoid the
  /// avoidance uses. Default 0.3 m x 0.15 m: the AR.Drone 2.0 indoor hull is 0.52 x 0.45 m
  /// and about 0.13 m tall, plus the tag cube.
  geometry::Ellipsoid contact{0.3, 0.15};
  /// Edge of the black square of the default tags (m), [0.02, 2].
  double tag_size_m = 0.2;
  /// Rotor frame: square span (m) and thickness (m) below the tag cube.
  double frame_span_m = 0.5;
  double frame_thickness_m = 0.03;
  /// Albedos in [0, 1].
  double body_albedo = 0.3;
  double frame_albedo = 0.12;
  double tag_white_albedo = 0.9;
  double tag_black_albedo = 0.05;
  void validate() const;
};

/// Forward camera of every drone.
struct CameraParams {
  int width_px = 640;                 ///< [16, 4096]
  int height_px = 360;                ///< [16, 4096]
  double hfov_deg = 92.0;             ///< horizontal field of view (deg), [10, 170]; AR.Drone 2.0
  double rate_hz = 30.0;              ///< (0, 1000]
  /// Camera position in the body frame (m): at the nose, just ahead of the tag cube.
  Vec3 position_body_m{0.16, 0.0, 0.0};
  /// Grey level of a white surface lit head-on is 255*exposure_gain*albedo*light, [0.05, 10].
  double exposure_gain = 1.25;
  /// Optical blur: Gaussian sigma (px), [0, 5]; 0 disables.
  double blur_sigma_px = 0.6;
  /// Additive Gaussian sensor noise (grey levels), [0, 50]. Default 0.5: the AR.Drone's
  /// H.264 stream smooths flat areas. Measured here: at sigma 1.0 AprilTag (decimate 1)
  /// needs about 10x longer per frame than at 0.5, because every 4x4 tile of a flat area
  /// then passes its min_white_black_diff test.
  double noise_sigma = 0.5;
  /// Exposure time for motion blur (s), [0, 0.1]; 0 disables.
  double exposure_time_s = 0.004;
  /// Background grey levels: 1 rad above the horizon, at the horizon, 1 rad below it
  /// (linear in elevation in between; the camera's roll is ignored).
  double background_top = 165.0;      ///< [0, 255]
  double background_horizon = 150.0;  ///< [0, 255]
  double background_floor = 120.0;    ///< [0, 255]
  /// Back-lit trials (per drone, per seed): probability that this drone's camera faces a
  /// bright source (window, lamp) for the whole trial, [0, 1]. Stray light then veils the
  /// image: grey = (1 - g) * grey + g * 255, with g drawn uniformly in
  /// [backlit_glare_min, backlit_glare_max]; the tag's contrast falls by (1 - g) and the
  /// detector decides from the image whether it can still decode it. Default 0 (a room
  /// without bright sources in the flight direction); the Table I experiment scenario sets
  /// its own value, argued there.
  double backlit_probability = 0.0;
  double backlit_glare_min = 0.85;    ///< [0, 1]
  double backlit_glare_max = 0.97;    ///< [backlit_glare_min, 1]
  void validate() const;
};

/// On-board odometry: the AR.Drone's downward-camera velocity and IMU attitude estimate.
/// Assumptions (navdata of a hovering AR.Drone indoors): white velocity noise 0.03 m/s,
/// a slowly wandering bias of 0.02 m/s, a per-vehicle scale error of 2 % (altitude error of
/// the optical flow), roll/pitch noise 0.2 deg, yaw drift about 1 deg.
struct OdometryParams {
  double rate_hz = 60.0;                 ///< (0, 1000]
  double velocity_noise_mps = 0.03;      ///< white, per horizontal component, [0, 2]
  double velocity_bias_sigma_mps = 0.02; ///< stationary sigma of the bias, [0, 2]
  double velocity_bias_time_s = 20.0;    ///< bias correlation time, (0, 1e4]
  double velocity_scale_sigma = 0.02;    ///< per-vehicle scale error sigma, [0, 0.5]
  double vertical_noise_mps = 0.02;      ///< [0, 2]
  double attitude_noise_rad = 0.0035;    ///< roll/pitch/yaw white noise, [0, 0.5]
  double yaw_bias_sigma_rad = 0.017;     ///< stationary sigma of the yaw bias, [0, 1]
  double yaw_bias_time_s = 60.0;         ///< (0, 1e4]
  double altitude_noise_m = 0.01;        ///< [0, 1]
  /// Indoor magnetic distortion of the heading estimate (rad), [0, 0.5]: the AR.Drone's yaw
  /// is gyro-integrated and pulled towards the magnetometer, and indoors (steel in floors,
  /// walls, cables) the field's direction varies by several degrees over a few metres, so
  /// the heading error changes as the drone flies through the room. Modelled as
  /// A*(sin(2 pi x/L + phi1) + sin(2 pi y/L + phi2))/sqrt(2) of the true position, the
  /// phases drawn per seed (where in the room the trial is flown). Each drone sees its own
  /// part of the field, so the two drones' world-aligned frames rotate differently while they
  /// approach: the asymmetric relative velocity the paper names as the cause of dances.
  /// Default 3 deg: an argued value (indoor heading errors of 5-10 deg and more are common
  /// near steel; the estimator's gyro fusion smooths part of it), not a measurement.
  double magnetic_heading_error_rad = 0.052;
  /// Spatial period L of the distortion (m), (0, 1e3]: a few metres (rebar spacing, beams).
  double magnetic_wavelength_m = 4.0;
  void validate() const;
};

/// Motion capture of every drone (truth, optionally with small noise).
struct MocapParams {
  double rate_hz = 100.0;             ///< (0, 1000]
  double position_noise_m = 0.0;      ///< [0, 0.1]
  double velocity_noise_mps = 0.0;    ///< [0, 1]
  void validate() const;
};

/// A face of the tag cube: body +x, +y, -x, -y.
enum class Face { front = 0, left = 1, back = 2, right = 3 };
const char* face_name(Face f);

/// One AprilTag (tag36h11) carried by a drone.
struct TagSpec {
  int id = 0;            ///< [0, 586]
  Face face = Face::front;
};

/// How a pilot (the human operator) flies one drone.
struct PilotSpec {
  enum class Type { straight, malicious, stationary, gamepad };
  Type type = Type::stationary;
  double speed_mps = 0.7;          ///< straight/malicious cruise speed, [0, 5]
  Vec3 direction{1.0, 0.0, 0.0};   ///< straight: world direction (normalised on load)
  double altitude_m = -1.0;        ///< held altitude (m); < 0: the start altitude
  double altitude_gain_per_s = 0.5;///< human altitude correction gain, [0, 5]
  double start_time_s = 1.0;       ///< hovers (zero) before this time, [0, 1e4]
  double reaction_time_s = 0.25;   ///< the operator acts on what they saw this long ago, [0, 2]
  double jitter_sigma_mps = 0.05;  ///< human stick jitter (OU, per axis), [0, 2]
  double jitter_time_s = 0.8;      ///< jitter correlation time, (0, 100]
  std::string target;              ///< malicious: name of the drone to steer at
  double lead_time_s = 0.0;        ///< malicious: aim at target position + lead * velocity
  // gamepad
  int device_index = 0;            ///< SDL joystick index, [0, 16]
  double deadzone = 0.1;           ///< [0, 0.9]
  double expo = 0.3;               ///< [0, 1]: 0 linear, 1 cubic
  double max_speed_mps = 1.0;      ///< full stick (m/s), (0, 5]
  double max_vz_mps = 0.5;         ///< full stick (m/s), (0, 5]
};
const char* pilot_type_name(PilotSpec::Type t);

/// One drone of a scenario.
struct DroneSpec {
  std::string name;                 ///< drone1, drone2, ... by default
  Vec3 start_position_m{0.0, 0.0, 2.0};
  double start_yaw_rad = 0.0;
  /// False: the drone never avoids (its pilot's velocity goes straight to the vehicle), as the
  /// paper's stationary non-cooperative drone. Read by the trial runner / launch files.
  bool cooperative = true;
  double tag_size_m = 0.2;          ///< black-square edge of this drone's tags (m)
  /// When this drone's camera takes its frames, as a fraction of the camera period, [0, 1):
  /// frame n is due at (n + camera_phase) / camera.rate_hz, n >= 1. Cameras of different drones
  /// run on their own clocks; 0 for every drone (the default) makes them all tick together.
  double camera_phase = 0.0;
  std::vector<TagSpec> tags;        ///< default: ids 4*index + face on all four faces
  PilotSpec pilot;
};

/// A whole scenario: seed, duration, world parameters, drones.
struct Scenario {
  std::uint64_t seed = 1;
  double duration_s = 30.0;         ///< (0, 1e5]
  double physics_rate_hz = 600.0;   ///< integration rate, [50, 10000]
  DynamicsParams dynamics;
  GustParams gusts;
  BodyParams body;
  CameraParams camera;
  /// The camera rig of every drone (rig.hpp); empty: the paper's single forward camera, the
  /// `camera:` section's geometry (rig_of()).
  std::vector<RigCamera> rig;
  /// The vehicles' yaw-rate loop (yaw.hpp), used once a drone is given yaw-rate commands.
  YawParams yaw;
  OdometryParams odometry;
  MocapParams mocap;
  std::vector<DroneSpec> drones;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
  /// Index of the drone with this name; throws std::out_of_range when none.
  std::size_t index_of(const std::string& name) const;
};

/// The default four-tag layout of drone `index`: id 4*index + face on each side face.
std::vector<TagSpec> default_tags(std::size_t index);

/// Reads a scenario from YAML. Every key is optional except `drones`; unknown keys, values out
/// of range and inconsistent drones (duplicate names or tag ids, unknown malicious target)
/// throw config::ConfigError naming the key and the reason. A top-level `pipeline:` section is
/// the drones' on-board settings (drone::PipelineConfig, read and checked by common/drone's
/// drone::load_drone_setup): the world passes over it. An experiment file (root key
/// `experiment:`) is refused with the command that writes one of its trials as a scenario.
Scenario scenario_from_yaml(const config::Node& root);
Scenario load_scenario_file(const std::string& path);
Scenario parse_scenario(const std::string& text, const std::string& source = "<string>");

/// The scenario as a scenario file that scenario_from_yaml reads back to an equal Scenario:
/// every field written, numbers in their shortest exact form (config::exact_number), every
/// drone's tags listed; the start yaw as the yaw_deg that reads back to the same radians (for
/// any yaw that came from a file; others within an ulp, and a yaw beyond +-360 deg, which no
/// file has, as the same heading within +-180 deg). Throws std::invalid_argument for an
/// invalid scenario.
std::string scenario_to_yaml(const Scenario& s);

/// The paper's head-on pair: drone1 at x = -4 m and drone2 at x = +4 m, 2 m up, facing each
/// other, straight pilots at 0.7 m/s along x. Used by tests and benchmarks.
Scenario head_on_scenario(std::uint64_t seed = 1);
/// n drones on a circle of radius_m at 2 m, each facing the centre and flying through it.
Scenario circle_scenario(std::size_t n, double radius_m, std::uint64_t seed = 1);

}  // namespace orcamesh::world
