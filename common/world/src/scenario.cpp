#include "orcamesh/world/scenario.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "orcamesh/config/config.hpp"
#include "field_checks.hpp"

namespace orcamesh::world {

namespace {

using detail::check;
using detail::in_range;

constexpr int kTagIdMax = 586;  // tag36h11 has 587 codes

}  // namespace

const char* face_name(Face f) {
  switch (f) {
    case Face::front: return "front";
    case Face::left: return "left";
    case Face::back: return "back";
    case Face::right: return "right";
  }
  return "?";
}

const char* pilot_type_name(PilotSpec::Type t) {
  switch (t) {
    case PilotSpec::Type::straight: return "straight";
    case PilotSpec::Type::malicious: return "malicious";
    case PilotSpec::Type::stationary: return "stationary";
    case PilotSpec::Type::gamepad: return "gamepad";
  }
  return "?";
}

void DynamicsParams::validate() const {
  in_range(tilt_max_rad, 0.0, 0.6, "dynamics.tilt_max_rad", true);
  in_range(attitude_time_constant_s, 0.0, 1.0, "dynamics.attitude_time_constant_s", true);
  in_range(drag_per_s, 0.0, 5.0, "dynamics.drag_per_s");
  in_range(velocity_gain_per_s, 0.0, 20.0, "dynamics.velocity_gain_per_s", true);
  in_range(vertical_time_constant_s, 0.0, 5.0, "dynamics.vertical_time_constant_s", true);
  in_range(vz_max_mps, 0.0, 5.0, "dynamics.vz_max_mps", true);
  in_range(max_speed_mps, 0.0, 10.0, "dynamics.max_speed_mps", true);
  in_range(command_timeout_s, 0.0, 10.0, "dynamics.command_timeout_s", true);
  in_range(actuation_delay_s, 0.0, 0.25, "dynamics.actuation_delay_s");
  in_range(gravity_mps2, 1.0, 20.0, "dynamics.gravity_mps2");
}

void GustParams::validate() const {
  in_range(sigma_mps, 0.0, 5.0, "gusts.sigma_mps");
  in_range(correlation_time_s, 0.0, 100.0, "gusts.correlation_time_s", true);
}

void BodyParams::validate() const {
  in_range(contact.radius_xy_m, 0.0, 5.0, "body.contact_radius_xy_m", true);
  in_range(contact.half_height_m, 0.0, 5.0, "body.contact_half_height_m", true);
  in_range(tag_size_m, 0.02, 2.0, "body.tag_size_m");
  in_range(frame_span_m, 0.0, 5.0, "body.frame_span_m");
  in_range(frame_thickness_m, 0.0, 1.0, "body.frame_thickness_m");
  in_range(body_albedo, 0.0, 1.0, "body.body_albedo");
  in_range(frame_albedo, 0.0, 1.0, "body.frame_albedo");
  in_range(tag_white_albedo, 0.0, 1.0, "body.tag_white_albedo");
  in_range(tag_black_albedo, 0.0, 1.0, "body.tag_black_albedo");
  check(tag_white_albedo > tag_black_albedo, "body.tag_white_albedo", "must be above tag_black_albedo");
}

void CameraParams::validate() const {
  in_range(width_px, 16, 4096, "camera.width_px");
  in_range(height_px, 16, 4096, "camera.height_px");
  in_range(hfov_deg, 10.0, 170.0, "camera.hfov_deg");
  in_range(rate_hz, 0.0, 1000.0, "camera.rate_hz", true);
  check(position_body_m.allFinite(), "camera.position_body_m", "must be finite");
  in_range(exposure_gain, 0.05, 10.0, "camera.exposure_gain");
  in_range(blur_sigma_px, 0.0, 5.0, "camera.blur_sigma_px");
  in_range(noise_sigma, 0.0, 50.0, "camera.noise_sigma");
  in_range(exposure_time_s, 0.0, 0.1, "camera.exposure_time_s");
  in_range(background_top, 0.0, 255.0, "camera.background_top");
  in_range(background_horizon, 0.0, 255.0, "camera.background_horizon");
  in_range(background_floor, 0.0, 255.0, "camera.background_floor");
  in_range(backlit_probability, 0.0, 1.0, "camera.backlit_probability");
  in_range(backlit_glare_min, 0.0, 1.0, "camera.backlit_glare_min");
  in_range(backlit_glare_max, backlit_glare_min, 1.0, "camera.backlit_glare_max");
}

void OdometryParams::validate() const {
  in_range(rate_hz, 0.0, 1000.0, "odometry.rate_hz", true);
  in_range(velocity_noise_mps, 0.0, 2.0, "odometry.velocity_noise_mps");
  in_range(velocity_bias_sigma_mps, 0.0, 2.0, "odometry.velocity_bias_sigma_mps");
  in_range(velocity_bias_time_s, 0.0, 1e4, "odometry.velocity_bias_time_s", true);
  in_range(velocity_scale_sigma, 0.0, 0.5, "odometry.velocity_scale_sigma");
  in_range(vertical_noise_mps, 0.0, 2.0, "odometry.vertical_noise_mps");
  in_range(attitude_noise_rad, 0.0, 0.5, "odometry.attitude_noise_rad");
  in_range(yaw_bias_sigma_rad, 0.0, 1.0, "odometry.yaw_bias_sigma_rad");
  in_range(yaw_bias_time_s, 0.0, 1e4, "odometry.yaw_bias_time_s", true);
  in_range(altitude_noise_m, 0.0, 1.0, "odometry.altitude_noise_m");
  in_range(magnetic_heading_error_rad, 0.0, 0.5, "odometry.magnetic_heading_error_rad");
  in_range(magnetic_wavelength_m, 0.0, 1e3, "odometry.magnetic_wavelength_m", true);
}

void MocapParams::validate() const {
  in_range(rate_hz, 0.0, 1000.0, "mocap.rate_hz", true);
  in_range(position_noise_m, 0.0, 0.1, "mocap.position_noise_m");
  in_range(velocity_noise_mps, 0.0, 1.0, "mocap.velocity_noise_mps");
}

std::vector<TagSpec> default_tags(std::size_t index) {
  std::vector<TagSpec> tags;
  for (int f = 0; f < 4; ++f) tags.push_back({static_cast<int>(4 * index) + f, static_cast<Face>(f)});
  return tags;
}

void Scenario::validate() const {
  in_range(duration_s, 0.0, 1e5, "duration_s", true);
  in_range(physics_rate_hz, 50.0, 10000.0, "physics_rate_hz");
  dynamics.validate();
  gusts.validate();
  body.validate();
  camera.validate();
  validate_rig(rig);
  yaw.validate();
  odometry.validate();
  mocap.validate();
  check(!drones.empty(), "drones", "must name at least one drone");
  std::set<std::string> names;
  std::set<int> ids;
  for (std::size_t i = 0; i < drones.size(); ++i) {
    const DroneSpec& d = drones[i];
    const std::string f = "drones[" + std::to_string(i) + "]";
    check(!d.name.empty(), f + ".name", "must not be empty");
    check(names.insert(d.name).second, f + ".name", "duplicate drone name '" + d.name + "'");
    check(d.start_position_m.allFinite(), f + ".start.position_m", "must be finite");
    check(std::isfinite(d.start_yaw_rad), f + ".start.yaw_deg", "must be finite");
    in_range(d.tag_size_m, 0.02, 2.0, f + ".tag_size_m");
    check(d.camera_phase >= 0.0 && d.camera_phase < 1.0, f + ".camera_phase", "must be in [0, 1)");
    std::set<int> faces;
    for (std::size_t k = 0; k < d.tags.size(); ++k) {
      const std::string tf = f + ".tags[" + std::to_string(k) + "]";
      check(d.tags[k].id >= 0 && d.tags[k].id <= kTagIdMax, tf + ".id", "must be a tag36h11 id in [0, 586]");
      check(ids.insert(d.tags[k].id).second, tf + ".id", "tag id " + std::to_string(d.tags[k].id) + " used twice");
      check(faces.insert(static_cast<int>(d.tags[k].face)).second, tf + ".face", "face used twice on one drone");
    }
    const PilotSpec& p = d.pilot;
    const std::string pf = f + ".pilot";
    in_range(p.speed_mps, 0.0, 5.0, pf + ".speed_mps");
    check(p.direction.allFinite() && p.direction.norm() > 1e-9, pf + ".direction", "must be a non-zero vector");
    check(std::isfinite(p.altitude_m), pf + ".altitude_m", "must be finite");
    in_range(p.altitude_gain_per_s, 0.0, 5.0, pf + ".altitude_gain_per_s");
    in_range(p.start_time_s, 0.0, 1e4, pf + ".start_time_s");
    in_range(p.reaction_time_s, 0.0, 2.0, pf + ".reaction_time_s");
    in_range(p.jitter_sigma_mps, 0.0, 2.0, pf + ".jitter_sigma_mps");
    in_range(p.jitter_time_s, 0.0, 100.0, pf + ".jitter_time_s", true);
    in_range(p.lead_time_s, 0.0, 10.0, pf + ".lead_time_s");
    in_range(p.device_index, 0, 16, pf + ".device_index");
    in_range(p.deadzone, 0.0, 0.9, pf + ".deadzone");
    in_range(p.expo, 0.0, 1.0, pf + ".expo");
    in_range(p.max_speed_mps, 0.0, 5.0, pf + ".max_speed_mps", true);
    in_range(p.max_vz_mps, 0.0, 5.0, pf + ".max_vz_mps", true);
    if (p.type == PilotSpec::Type::malicious) {
      check(!p.target.empty(), pf + ".target", "a malicious pilot needs a target drone name");
      check(p.target != d.name, pf + ".target", "must name another drone");
    }
  }
  for (std::size_t i = 0; i < drones.size(); ++i) {
    const PilotSpec& p = drones[i].pilot;
    if (p.type == PilotSpec::Type::malicious) {
      check(names.count(p.target) > 0, "drones[" + std::to_string(i) + "].pilot.target",
            "unknown drone '" + p.target + "'");
    }
  }
}

std::size_t Scenario::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < drones.size(); ++i) {
    if (drones[i].name == name) return i;
  }
  throw std::out_of_range("no drone named '" + name + "'");
}

namespace {

using config::Node;

Vec3 read_vec3(const Node& n, std::string_view key, const Vec3& fallback) {
  if (!n.has(key)) return fallback;
  const std::vector<double> v = n.get<std::vector<double>>(key);
  if (v.size() != 3) n.fail(key, "must be a list of 3 numbers, got " + std::to_string(v.size()));
  const Vec3 out(v[0], v[1], v[2]);
  if (!out.allFinite()) n.fail(key, "must be finite");
  return out;
}

double num(const Node& n, std::string_view key, double fallback, double lo, double hi) {
  return n.number_in(key, fallback, lo, hi);
}

void read_dynamics(const Node& n, DynamicsParams& p) {
  p.tilt_max_rad = num(n, "tilt_max_rad", p.tilt_max_rad, 1e-6, 0.6);
  p.attitude_time_constant_s = num(n, "attitude_time_constant_s", p.attitude_time_constant_s, 1e-4, 1.0);
  p.drag_per_s = num(n, "drag_per_s", p.drag_per_s, 0.0, 5.0);
  p.velocity_gain_per_s = num(n, "velocity_gain_per_s", p.velocity_gain_per_s, 1e-3, 20.0);
  p.vertical_time_constant_s = num(n, "vertical_time_constant_s", p.vertical_time_constant_s, 1e-3, 5.0);
  p.vz_max_mps = num(n, "vz_max_mps", p.vz_max_mps, 1e-3, 5.0);
  p.max_speed_mps = num(n, "max_speed_mps", p.max_speed_mps, 1e-3, 10.0);
  p.command_timeout_s = num(n, "command_timeout_s", p.command_timeout_s, 1e-3, 10.0);
  p.actuation_delay_s = num(n, "actuation_delay_s", p.actuation_delay_s, 0.0, 0.25);
  p.gravity_mps2 = num(n, "gravity_mps2", p.gravity_mps2, 1.0, 20.0);
}

void read_gusts(const Node& n, GustParams& p) {
  p.sigma_mps = num(n, "sigma_mps", p.sigma_mps, 0.0, 5.0);
  p.correlation_time_s = num(n, "correlation_time_s", p.correlation_time_s, 1e-3, 100.0);
}

void read_body(const Node& n, BodyParams& p) {
  p.contact.radius_xy_m = num(n, "contact_radius_xy_m", p.contact.radius_xy_m, 1e-3, 5.0);
  p.contact.half_height_m = num(n, "contact_half_height_m", p.contact.half_height_m, 1e-3, 5.0);
  p.tag_size_m = num(n, "tag_size_m", p.tag_size_m, 0.02, 2.0);
  p.frame_span_m = num(n, "frame_span_m", p.frame_span_m, 0.0, 5.0);
  p.frame_thickness_m = num(n, "frame_thickness_m", p.frame_thickness_m, 0.0, 1.0);
  p.body_albedo = num(n, "body_albedo", p.body_albedo, 0.0, 1.0);
  p.frame_albedo = num(n, "frame_albedo", p.frame_albedo, 0.0, 1.0);
  p.tag_white_albedo = num(n, "tag_white_albedo", p.tag_white_albedo, 0.0, 1.0);
  p.tag_black_albedo = num(n, "tag_black_albedo", p.tag_black_albedo, 0.0, 1.0);
  if (p.tag_white_albedo <= p.tag_black_albedo) n.fail("tag_white_albedo", "must be above tag_black_albedo");
}

void read_camera(const Node& n, CameraParams& p) {
  p.width_px = static_cast<int>(num(n, "width_px", p.width_px, 16, 4096));
  p.height_px = static_cast<int>(num(n, "height_px", p.height_px, 16, 4096));
  if (n.has("width_px") && n.get<double>("width_px") != p.width_px) n.fail("width_px", "must be an integer");
  if (n.has("height_px") && n.get<double>("height_px") != p.height_px) n.fail("height_px", "must be an integer");
  p.hfov_deg = num(n, "hfov_deg", p.hfov_deg, 10.0, 170.0);
  p.rate_hz = num(n, "rate_hz", p.rate_hz, 1e-3, 1000.0);
  p.position_body_m = read_vec3(n, "position_body_m", p.position_body_m);
  p.exposure_gain = num(n, "exposure_gain", p.exposure_gain, 0.05, 10.0);
  p.blur_sigma_px = num(n, "blur_sigma_px", p.blur_sigma_px, 0.0, 5.0);
  p.noise_sigma = num(n, "noise_sigma", p.noise_sigma, 0.0, 50.0);
  p.exposure_time_s = num(n, "exposure_time_s", p.exposure_time_s, 0.0, 0.1);
  p.background_top = num(n, "background_top", p.background_top, 0.0, 255.0);
  p.background_horizon = num(n, "background_horizon", p.background_horizon, 0.0, 255.0);
  p.background_floor = num(n, "background_floor", p.background_floor, 0.0, 255.0);
  p.backlit_probability = num(n, "backlit_probability", p.backlit_probability, 0.0, 1.0);
  p.backlit_glare_min = num(n, "backlit_glare_min", p.backlit_glare_min, 0.0, 1.0);
  p.backlit_glare_max = num(n, "backlit_glare_max", p.backlit_glare_max, 0.0, 1.0);
}

void read_odometry(const Node& n, OdometryParams& p) {
  p.rate_hz = num(n, "rate_hz", p.rate_hz, 1e-3, 1000.0);
  p.velocity_noise_mps = num(n, "velocity_noise_mps", p.velocity_noise_mps, 0.0, 2.0);
  p.velocity_bias_sigma_mps = num(n, "velocity_bias_sigma_mps", p.velocity_bias_sigma_mps, 0.0, 2.0);
  p.velocity_bias_time_s = num(n, "velocity_bias_time_s", p.velocity_bias_time_s, 1e-3, 1e4);
  p.velocity_scale_sigma = num(n, "velocity_scale_sigma", p.velocity_scale_sigma, 0.0, 0.5);
  p.vertical_noise_mps = num(n, "vertical_noise_mps", p.vertical_noise_mps, 0.0, 2.0);
  p.attitude_noise_rad = num(n, "attitude_noise_rad", p.attitude_noise_rad, 0.0, 0.5);
  p.yaw_bias_sigma_rad = num(n, "yaw_bias_sigma_rad", p.yaw_bias_sigma_rad, 0.0, 1.0);
  p.yaw_bias_time_s = num(n, "yaw_bias_time_s", p.yaw_bias_time_s, 1e-3, 1e4);
  p.altitude_noise_m = num(n, "altitude_noise_m", p.altitude_noise_m, 0.0, 1.0);
  p.magnetic_heading_error_rad = num(n, "magnetic_heading_error_rad", p.magnetic_heading_error_rad, 0.0, 0.5);
  p.magnetic_wavelength_m = num(n, "magnetic_wavelength_m", p.magnetic_wavelength_m, 1e-3, 1e3);
}

void read_mocap(const Node& n, MocapParams& p) {
  p.rate_hz = num(n, "rate_hz", p.rate_hz, 1e-3, 1000.0);
  p.position_noise_m = num(n, "position_noise_m", p.position_noise_m, 0.0, 0.1);
  p.velocity_noise_mps = num(n, "velocity_noise_mps", p.velocity_noise_mps, 0.0, 1.0);
}

Face read_face(const Node& n) {
  const std::string s = n.get<std::string>("face");
  for (int f = 0; f < 4; ++f) {
    if (s == face_name(static_cast<Face>(f))) return static_cast<Face>(f);
  }
  n.fail("face", "must be one of front, left, back, right (got '" + s + "')");
}

void read_pilot(const Node& n, PilotSpec& p) {
  const std::string type = n.get_or<std::string>("type", "stationary");
  bool known = false;
  for (auto t : {PilotSpec::Type::straight, PilotSpec::Type::malicious, PilotSpec::Type::stationary,
                 PilotSpec::Type::gamepad}) {
    if (type == pilot_type_name(t)) {
      p.type = t;
      known = true;
    }
  }
  if (!known) n.fail("type", "must be one of straight, malicious, stationary, gamepad (got '" + type + "')");
  p.speed_mps = num(n, "speed_mps", p.speed_mps, 0.0, 5.0);
  p.direction = read_vec3(n, "direction", p.direction);
  if (p.direction.norm() < 1e-9) n.fail("direction", "must be a non-zero vector");
  // A direction already unit to rounding is kept as it is, so that a written (normalised)
  // direction reads back bit for bit (scenario_to_yaml); normalising it again may move it by an ulp.
  if (std::abs(p.direction.norm() - 1.0) > 4.0 * std::numeric_limits<double>::epsilon()) p.direction.normalize();
  p.altitude_m = num(n, "altitude_m", p.altitude_m, -1.0, 100.0);
  p.altitude_gain_per_s = num(n, "altitude_gain_per_s", p.altitude_gain_per_s, 0.0, 5.0);
  p.start_time_s = num(n, "start_time_s", p.start_time_s, 0.0, 1e4);
  p.reaction_time_s = num(n, "reaction_time_s", p.reaction_time_s, 0.0, 2.0);
  p.jitter_sigma_mps = num(n, "jitter_sigma_mps", p.jitter_sigma_mps, 0.0, 2.0);
  p.jitter_time_s = num(n, "jitter_time_s", p.jitter_time_s, 1e-3, 100.0);
  p.target = n.get_or<std::string>("target", p.target);
  p.lead_time_s = num(n, "lead_time_s", p.lead_time_s, 0.0, 10.0);
  p.device_index = static_cast<int>(num(n, "device_index", p.device_index, 0, 16));
  p.deadzone = num(n, "deadzone", p.deadzone, 0.0, 0.9);
  p.expo = num(n, "expo", p.expo, 0.0, 1.0);
  p.max_speed_mps = num(n, "max_speed_mps", p.max_speed_mps, 1e-3, 5.0);
  p.max_vz_mps = num(n, "max_vz_mps", p.max_vz_mps, 1e-3, 5.0);
  if (p.type == PilotSpec::Type::malicious && p.target.empty()) {
    n.fail("target", "a malicious pilot needs a target drone name");
  }
}

}  // namespace

Scenario scenario_from_yaml(const Node& root) {
  Scenario s;
  if (!root.is_map()) root.fail("", "a scenario must be a map");
  if (root.has("experiment")) {
    root.fail("experiment", "this is an experiment file, not a scenario: `orcamesh_experiments FILE --write-trial K "
                            "--out SCENARIO.yaml` writes its trial K as a scenario");
  }
  // The drones' on-board section (drone::PipelineConfig), read and checked by the drone setup
  // (common/drone, drone::load_drone_setup); the world has no use for it.
  root.pass_over("pipeline");
  const double seed = root.number_in("seed", 1.0, 0.0, 9007199254740992.0);
  if (seed != std::floor(seed)) root.fail("seed", "must be a non-negative integer");
  s.seed = static_cast<std::uint64_t>(seed);
  s.duration_s = root.number_in("duration_s", s.duration_s, 1e-6, 1e5);
  s.physics_rate_hz = root.number_in("physics_rate_hz", s.physics_rate_hz, 50.0, 10000.0);
  if (auto n = root.optional_child("dynamics")) read_dynamics(*n, s.dynamics);
  if (auto n = root.optional_child("gusts")) read_gusts(*n, s.gusts);
  if (auto n = root.optional_child("body")) read_body(*n, s.body);
  if (auto n = root.optional_child("camera")) read_camera(*n, s.camera);
  if (auto n = root.optional_child("rig")) s.rig = rig_from_yaml(*n, s.camera);
  if (auto n = root.optional_child("yaw")) {
    s.yaw.max_rate_radps = n->number_in("max_rate_radps", s.yaw.max_rate_radps, 1e-3, 6.0);
    s.yaw.time_constant_s = n->number_in("time_constant_s", s.yaw.time_constant_s, 1e-3, 2.0);
  }
  if (auto n = root.optional_child("odometry")) read_odometry(*n, s.odometry);
  if (auto n = root.optional_child("mocap")) read_mocap(*n, s.mocap);

  const Node drones = root.child("drones");
  const std::size_t count = drones.size();
  if (count == 0) drones.fail("", "must name at least one drone");
  std::set<std::string> names;
  for (std::size_t i = 0; i < count; ++i) {
    const Node dn = drones.at(i);
    DroneSpec d;
    d.name = dn.get_or<std::string>("name", "drone" + std::to_string(i + 1));
    if (d.name.empty()) dn.fail("name", "must not be empty");
    if (!names.insert(d.name).second) dn.fail("name", "duplicate drone name '" + d.name + "'");
    if (auto st = dn.optional_child("start")) {
      d.start_position_m = read_vec3(*st, "position_m", d.start_position_m);
      d.start_yaw_rad = st->number_in("yaw_deg", 0.0, -360.0, 360.0) * M_PI / 180.0;
    }
    d.cooperative = dn.get_or<bool>("cooperative", true);
    d.tag_size_m = dn.number_in("tag_size_m", s.body.tag_size_m, 0.02, 2.0);
    d.camera_phase = dn.number_in("camera_phase", d.camera_phase, 0.0, 1.0);
    if (d.camera_phase >= 1.0) dn.fail("camera_phase", "must be < 1 (a fraction of the camera period)");
    if (auto tags = dn.optional_child("tags")) {
      for (std::size_t k = 0; k < tags->size(); ++k) {
        const Node tn = tags->at(k);
        TagSpec t;
        const double id = tn.number_in("id", 0.0, 586.0);
        if (id != std::floor(id)) tn.fail("id", "must be an integer");
        t.id = static_cast<int>(id);
        t.face = read_face(tn);
        d.tags.push_back(t);
      }
    } else {
      d.tags = default_tags(i);
    }
    if (auto pn = dn.optional_child("pilot")) read_pilot(*pn, d.pilot);
    s.drones.push_back(d);
  }
  root.reject_unknown_keys();
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    // Cross-field checks (duplicate tag ids, unknown targets): name the key from the message.
    const std::string msg = e.what();
    const auto colon = msg.find(": ");
    throw config::ConfigError(root.source(), msg.substr(0, colon),
                              colon == std::string::npos ? msg : msg.substr(colon + 2));
  }
  return s;
}

Scenario load_scenario_file(const std::string& path) { return scenario_from_yaml(config::Node::load_file(path)); }

Scenario parse_scenario(const std::string& text, const std::string& source) {
  return scenario_from_yaml(config::Node::parse(text, source));
}

namespace {

std::string exact(double v) { return config::exact_number(v); }

// The yaw_deg whose reading (yaw_deg * M_PI / 180, as scenario_from_yaml computes it) gives
// exactly `yaw_rad`: found next to yaw_rad * 180 / M_PI for every yaw that came from a file,
// since that file's own yaw_deg is one; otherwise the nearest (an ulp away at most). A yaw
// beyond the file's +-360 deg (only a scenario built in code has one) is written as the same
// heading within +-180 deg.
double yaw_deg_reading_back_as(double yaw_rad) {
  if (std::abs(yaw_rad) > 2.0 * M_PI) yaw_rad = std::remainder(yaw_rad, 2.0 * M_PI);
  const double d0 = yaw_rad * 180.0 / M_PI;
  double up = d0, down = d0;
  for (int k = 0; k < 16; ++k) {
    if (up * M_PI / 180.0 == yaw_rad) return up;
    if (down * M_PI / 180.0 == yaw_rad) return down;
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    down = std::nextafter(down, -std::numeric_limits<double>::infinity());
  }
  return d0;
}

void emit_vec3(YAML::Emitter& out, const Vec3& v) {
  out << YAML::Flow << YAML::BeginSeq << exact(v.x()) << exact(v.y()) << exact(v.z()) << YAML::EndSeq;
}

template <typename T>
void emit_key(YAML::Emitter& out, const char* key, const T& value) {
  out << YAML::Key << key << YAML::Value << value;
}

}  // namespace

std::string scenario_to_yaml(const Scenario& s) {
  s.validate();
  YAML::Emitter out;
  out << YAML::BeginMap;
  emit_key(out, "seed", std::to_string(s.seed));
  emit_key(out, "duration_s", exact(s.duration_s));
  emit_key(out, "physics_rate_hz", exact(s.physics_rate_hz));

  const DynamicsParams& dy = s.dynamics;
  out << YAML::Key << "dynamics" << YAML::Value << YAML::BeginMap;
  emit_key(out, "tilt_max_rad", exact(dy.tilt_max_rad));
  emit_key(out, "attitude_time_constant_s", exact(dy.attitude_time_constant_s));
  emit_key(out, "drag_per_s", exact(dy.drag_per_s));
  emit_key(out, "velocity_gain_per_s", exact(dy.velocity_gain_per_s));
  emit_key(out, "vertical_time_constant_s", exact(dy.vertical_time_constant_s));
  emit_key(out, "vz_max_mps", exact(dy.vz_max_mps));
  emit_key(out, "max_speed_mps", exact(dy.max_speed_mps));
  emit_key(out, "command_timeout_s", exact(dy.command_timeout_s));
  emit_key(out, "actuation_delay_s", exact(dy.actuation_delay_s));
  emit_key(out, "gravity_mps2", exact(dy.gravity_mps2));
  out << YAML::EndMap;

  out << YAML::Key << "gusts" << YAML::Value << YAML::BeginMap;
  emit_key(out, "sigma_mps", exact(s.gusts.sigma_mps));
  emit_key(out, "correlation_time_s", exact(s.gusts.correlation_time_s));
  out << YAML::EndMap;

  const BodyParams& b = s.body;
  out << YAML::Key << "body" << YAML::Value << YAML::BeginMap;
  emit_key(out, "contact_radius_xy_m", exact(b.contact.radius_xy_m));
  emit_key(out, "contact_half_height_m", exact(b.contact.half_height_m));
  emit_key(out, "tag_size_m", exact(b.tag_size_m));
  emit_key(out, "frame_span_m", exact(b.frame_span_m));
  emit_key(out, "frame_thickness_m", exact(b.frame_thickness_m));
  emit_key(out, "body_albedo", exact(b.body_albedo));
  emit_key(out, "frame_albedo", exact(b.frame_albedo));
  emit_key(out, "tag_white_albedo", exact(b.tag_white_albedo));
  emit_key(out, "tag_black_albedo", exact(b.tag_black_albedo));
  out << YAML::EndMap;

  const CameraParams& c = s.camera;
  out << YAML::Key << "camera" << YAML::Value << YAML::BeginMap;
  emit_key(out, "width_px", std::to_string(c.width_px));
  emit_key(out, "height_px", std::to_string(c.height_px));
  emit_key(out, "hfov_deg", exact(c.hfov_deg));
  emit_key(out, "rate_hz", exact(c.rate_hz));
  out << YAML::Key << "position_body_m" << YAML::Value;
  emit_vec3(out, c.position_body_m);
  emit_key(out, "exposure_gain", exact(c.exposure_gain));
  emit_key(out, "blur_sigma_px", exact(c.blur_sigma_px));
  emit_key(out, "noise_sigma", exact(c.noise_sigma));
  emit_key(out, "exposure_time_s", exact(c.exposure_time_s));
  emit_key(out, "background_top", exact(c.background_top));
  emit_key(out, "background_horizon", exact(c.background_horizon));
  emit_key(out, "background_floor", exact(c.background_floor));
  emit_key(out, "backlit_probability", exact(c.backlit_probability));
  emit_key(out, "backlit_glare_min", exact(c.backlit_glare_min));
  emit_key(out, "backlit_glare_max", exact(c.backlit_glare_max));
  out << YAML::EndMap;

  const OdometryParams& o = s.odometry;
  out << YAML::Key << "odometry" << YAML::Value << YAML::BeginMap;
  emit_key(out, "rate_hz", exact(o.rate_hz));
  emit_key(out, "velocity_noise_mps", exact(o.velocity_noise_mps));
  emit_key(out, "velocity_bias_sigma_mps", exact(o.velocity_bias_sigma_mps));
  emit_key(out, "velocity_bias_time_s", exact(o.velocity_bias_time_s));
  emit_key(out, "velocity_scale_sigma", exact(o.velocity_scale_sigma));
  emit_key(out, "vertical_noise_mps", exact(o.vertical_noise_mps));
  emit_key(out, "attitude_noise_rad", exact(o.attitude_noise_rad));
  emit_key(out, "yaw_bias_sigma_rad", exact(o.yaw_bias_sigma_rad));
  emit_key(out, "yaw_bias_time_s", exact(o.yaw_bias_time_s));
  emit_key(out, "altitude_noise_m", exact(o.altitude_noise_m));
  emit_key(out, "magnetic_heading_error_rad", exact(o.magnetic_heading_error_rad));
  emit_key(out, "magnetic_wavelength_m", exact(o.magnetic_wavelength_m));
  out << YAML::EndMap;

  if (!s.rig.empty()) {
    out << YAML::Key << "rig" << YAML::Value;
    emit_rig(out, s.rig);
  }
  out << YAML::Key << "yaw" << YAML::Value << YAML::BeginMap;
  emit_key(out, "max_rate_radps", exact(s.yaw.max_rate_radps));
  emit_key(out, "time_constant_s", exact(s.yaw.time_constant_s));
  out << YAML::EndMap;

  out << YAML::Key << "mocap" << YAML::Value << YAML::BeginMap;
  emit_key(out, "rate_hz", exact(s.mocap.rate_hz));
  emit_key(out, "position_noise_m", exact(s.mocap.position_noise_m));
  emit_key(out, "velocity_noise_mps", exact(s.mocap.velocity_noise_mps));
  out << YAML::EndMap;

  out << YAML::Key << "drones" << YAML::Value << YAML::BeginSeq;
  for (const DroneSpec& d : s.drones) {
    out << YAML::BeginMap;
    emit_key(out, "name", d.name);
    out << YAML::Key << "start" << YAML::Value << YAML::BeginMap << YAML::Key << "position_m" << YAML::Value;
    emit_vec3(out, d.start_position_m);
    emit_key(out, "yaw_deg", exact(yaw_deg_reading_back_as(d.start_yaw_rad)));
    out << YAML::EndMap;
    emit_key(out, "cooperative", d.cooperative);
    emit_key(out, "tag_size_m", exact(d.tag_size_m));
    emit_key(out, "camera_phase", exact(d.camera_phase));
    out << YAML::Key << "tags" << YAML::Value << YAML::BeginSeq;
    for (const TagSpec& t : d.tags) {
      out << YAML::Flow << YAML::BeginMap;
      emit_key(out, "id", std::to_string(t.id));
      emit_key(out, "face", std::string(face_name(t.face)));
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
    const PilotSpec& p = d.pilot;
    out << YAML::Key << "pilot" << YAML::Value << YAML::BeginMap;
    emit_key(out, "type", std::string(pilot_type_name(p.type)));
    emit_key(out, "speed_mps", exact(p.speed_mps));
    out << YAML::Key << "direction" << YAML::Value;
    emit_vec3(out, p.direction);
    emit_key(out, "altitude_m", exact(p.altitude_m));
    emit_key(out, "altitude_gain_per_s", exact(p.altitude_gain_per_s));
    emit_key(out, "start_time_s", exact(p.start_time_s));
    emit_key(out, "reaction_time_s", exact(p.reaction_time_s));
    emit_key(out, "jitter_sigma_mps", exact(p.jitter_sigma_mps));
    emit_key(out, "jitter_time_s", exact(p.jitter_time_s));
    if (!p.target.empty()) emit_key(out, "target", p.target);
    emit_key(out, "lead_time_s", exact(p.lead_time_s));
    emit_key(out, "device_index", std::to_string(p.device_index));
    emit_key(out, "deadzone", exact(p.deadzone));
    emit_key(out, "expo", exact(p.expo));
    emit_key(out, "max_speed_mps", exact(p.max_speed_mps));
    emit_key(out, "max_vz_mps", exact(p.max_vz_mps));
    out << YAML::EndMap;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::EndMap;
  if (!out.good()) throw std::logic_error(std::string("scenario_to_yaml: ") + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

Scenario head_on_scenario(std::uint64_t seed) {
  Scenario s;
  s.seed = seed;
  s.duration_s = 20.0;
  for (int k = 0; k < 2; ++k) {
    DroneSpec d;
    d.name = "drone" + std::to_string(k + 1);
    const double sign = k == 0 ? -1.0 : 1.0;
    d.start_position_m = Vec3(4.0 * sign, 0.0, 2.0);
    d.start_yaw_rad = k == 0 ? 0.0 : M_PI;
    d.tags = default_tags(static_cast<std::size_t>(k));
    d.pilot.type = PilotSpec::Type::straight;
    d.pilot.direction = Vec3(-sign, 0.0, 0.0);
    d.pilot.speed_mps = 0.7;
    d.pilot.altitude_m = 2.0;
    s.drones.push_back(d);
  }
  return s;
}

Scenario circle_scenario(std::size_t n, double radius_m, std::uint64_t seed) {
  Scenario s;
  s.seed = seed;
  for (std::size_t k = 0; k < n; ++k) {
    DroneSpec d;
    d.name = "drone" + std::to_string(k + 1);
    const double a = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(n);
    d.start_position_m = Vec3(radius_m * std::cos(a), radius_m * std::sin(a), 2.0);
    d.start_yaw_rad = a + M_PI;
    d.tags = default_tags(k);
    d.pilot.type = PilotSpec::Type::straight;
    d.pilot.direction = Vec3(-std::cos(a), -std::sin(a), 0.0);
    d.pilot.altitude_m = 2.0;
    s.drones.push_back(d);
  }
  return s;
}

}  // namespace orcamesh::world
