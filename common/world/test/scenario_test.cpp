// Scenario files: the shipped ones load with the paper's defaults; every bad file fails with
// the key and the reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "orcamesh/config/config.hpp"
#include "orcamesh/world/scenario.hpp"

namespace orcamesh::world {
namespace {

const std::string kDir = ORCAMESH_SCENARIO_DIR;
constexpr double kPi = 3.14159265358979323846;

TEST(Scenario, ShippedHeadOnHasTwoDronesFacingEachOtherWithPaperDefaults) {
  const Scenario s = load_scenario_file(kDir + "/head_on.yaml");
  ASSERT_EQ(s.drones.size(), 2u);
  EXPECT_EQ(s.drones[0].name, "drone1");
  EXPECT_EQ(s.drones[1].name, "drone2");
  EXPECT_EQ(s.camera.width_px, 640);
  EXPECT_EQ(s.camera.height_px, 360);
  EXPECT_DOUBLE_EQ(s.camera.hfov_deg, 92.0);
  EXPECT_DOUBLE_EQ(s.camera.rate_hz, 30.0);
  EXPECT_DOUBLE_EQ(s.odometry.rate_hz, 60.0);
  EXPECT_DOUBLE_EQ(s.mocap.rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(s.drones[0].start_position_m.z(), 2.0);
  EXPECT_NEAR(s.drones[1].start_yaw_rad, M_PI, 1e-12);
  EXPECT_EQ(s.drones[0].pilot.type, PilotSpec::Type::straight);
  EXPECT_DOUBLE_EQ(s.drones[1].pilot.direction.x(), -1.0);
  // Default tag layout: 4 per drone, id = 4 * index + face.
  ASSERT_EQ(s.drones[1].tags.size(), 4u);
  for (int f = 0; f < 4; ++f) {
    EXPECT_EQ(s.drones[1].tags[f].id, 4 + f);
    EXPECT_EQ(static_cast<int>(s.drones[1].tags[f].face), f);
  }
  EXPECT_DOUBLE_EQ(s.drones[0].tag_size_m, 0.2);
}

TEST(Scenario, ShippedCrossingAndNoncooperativeLoad) {
  const Scenario c = load_scenario_file(kDir + "/crossing_4.yaml");
  EXPECT_EQ(c.drones.size(), 4u);
  const Scenario n = load_scenario_file(kDir + "/noncooperative.yaml");
  ASSERT_EQ(n.drones.size(), 2u);
  EXPECT_FALSE(n.drones[1].cooperative);
  EXPECT_EQ(n.drones[1].pilot.type, PilotSpec::Type::stationary);
  EXPECT_TRUE(n.drones[0].cooperative);
  const Scenario m = load_scenario_file(kDir + "/malicious.yaml");
  EXPECT_EQ(m.drones[0].pilot.type, PilotSpec::Type::malicious);
  EXPECT_EQ(m.drones[0].pilot.target, "drone2");
}

// crossing_4.yaml must be a crossing a forward camera can handle: for every pair of drones
// that would come within 2 m of each other flying their pilots' straight lines (no avoidance),
// each sees the other inside its field of view less 15 deg of margin (room for the turn of the
// manoeuvre) at every moment of the 4 s before the closest approach. Also: at least two pairs
// are in conflict (it is a crossing, not four drones flying apart). The former 60 deg crossing
// failed this (its drone2/drone4 pair at a 60 deg bearing) and collided in flight.
TEST(Scenario, ShippedCrossing4_EveryConflictingPairSeesEachOtherInTheCamera) {
  const Scenario c = load_scenario_file(kDir + "/crossing_4.yaml");
  ASSERT_EQ(c.drones.size(), 4u);
  const double half_fov_rad = 0.5 * c.camera.hfov_deg * kPi / 180.0;
  const double margin_rad = 15.0 * kPi / 180.0;
  auto pos = [&](const DroneSpec& d, double t) -> Vec3 {
    const double flying = std::max(0.0, t - d.pilot.start_time_s);
    return d.start_position_m + d.pilot.direction.normalized() * d.pilot.speed_mps * flying;
  };
  int conflicts = 0;
  for (std::size_t i = 0; i < c.drones.size(); ++i) {
    for (std::size_t j = i + 1; j < c.drones.size(); ++j) {
      const DroneSpec& a = c.drones[i];
      const DroneSpec& b = c.drones[j];
      ASSERT_EQ(a.pilot.type, PilotSpec::Type::straight);
      ASSERT_EQ(b.pilot.type, PilotSpec::Type::straight);
      double t_min = 0.0, d_min = 1e9;
      for (double t = 0.0; t <= c.duration_s; t += 0.01) {
        const double d = (pos(b, t) - pos(a, t)).head<2>().norm();
        if (d < d_min) { d_min = d; t_min = t; }
      }
      if (d_min >= 2.0) continue;
      ++conflicts;
      for (double t = std::max(0.0, t_min - 4.0); t < t_min - 0.05; t += 0.05) {
        for (int k = 0; k < 2; ++k) {
          const DroneSpec& self = k == 0 ? a : b;
          const DroneSpec& other = k == 0 ? b : a;
          const Vec3 rel = pos(other, t) - pos(self, t);
          const Vec3 dir = self.pilot.direction.normalized();
          const double bearing = std::abs(std::atan2(dir.x() * rel.y() - dir.y() * rel.x(), dir.x() * rel.x() + dir.y() * rel.y()));
          EXPECT_LT(bearing, half_fov_rad - margin_rad)
              << self.name << " does not see " << other.name << " at t=" << t << " s (closest " << d_min << " m at "
              << t_min << " s), bearing " << bearing * 180.0 / kPi << " deg";
        }
      }
    }
  }
  EXPECT_GE(conflicts, 2);
}

// Parses `text` and expects a ConfigError naming `key` with `reason` in its message.
void expect_error(const std::string& text, const std::string& key, const std::string& reason) {
  try {
    parse_scenario(text, "bad.yaml");
    ADD_FAILURE() << "no error for key " << key;
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
  }
}

const std::string kDrones = "drones:\n  - name: a\n  - name: b\n";

TEST(Scenario, UnknownKeyIsNamed) {
  expect_error("camera:\n  widht_px: 640\n" + kDrones, "camera.widht_px", "unknown key");
  expect_error(kDrones + "colour: red\n", "colour", "unknown key");
  expect_error("drones:\n  - name: a\n    pilot: {type: straight, sped_mps: 1}\n", "drones[0].pilot.sped_mps",
               "unknown key");
}

TEST(Scenario, OutOfRangeValueIsNamedWithItsRange) {
  expect_error("camera:\n  hfov_deg: 200\n" + kDrones, "camera.hfov_deg", "must be in [10, 170]");
  expect_error("dynamics:\n  tilt_max_rad: -0.1\n" + kDrones, "dynamics.tilt_max_rad", "must be in");
  expect_error("dynamics:\n  actuation_delay_s: 0.3\n" + kDrones, "dynamics.actuation_delay_s", "must be in [0, 0.25]");
  expect_error("odometry:\n  rate_hz: .nan\n" + kDrones, "odometry.rate_hz", "must be a finite number");
  expect_error("camera:\n  width_px: 640.5\n" + kDrones, "camera.width_px", "integer");
  expect_error("drones:\n  - camera_phase: 1\n", "drones[0].camera_phase", "must be < 1");
  expect_error("drones:\n  - camera_phase: -0.25\n", "drones[0].camera_phase", "must be in");
}

TEST(Scenario, WrongTypesAndShapesAreNamed) {
  expect_error("camera:\n  hfov_deg: wide\n" + kDrones, "camera.hfov_deg", "cannot be read as a number");
  expect_error("drones:\n  - start: {position_m: [1, 2]}\n", "drones[0].start.position_m", "3 numbers");
  expect_error("drones:\n  - tags: [{id: 3, face: top}]\n", "drones[0].tags[0].face", "front, left, back, right");
  expect_error("drones:\n  - pilot: {type: kamikaze}\n", "drones[0].pilot.type", "must be one of");
  expect_error("seed: 1\n", "drones", "required but missing");
  expect_error("drones: []\n", "drones", "at least one drone");
}

TEST(Scenario, InconsistentDronesAreNamed) {
  expect_error("drones:\n  - name: a\n  - name: a\n", "drones[1].name", "duplicate");
  expect_error("drones:\n  - tags: [{id: 0, face: front}]\n  - tags: [{id: 0, face: back}]\n", "drones[1].tags[0].id",
               "used twice");
  expect_error("drones:\n  - tags: [{id: 0, face: front}, {id: 1, face: front}]\n", "drones[0].tags[1].face",
               "face used twice");
  expect_error("drones:\n  - pilot: {type: malicious}\n", "drones[0].pilot.target", "needs a target");
  expect_error("drones:\n  - name: a\n    pilot: {type: malicious, target: zz}\n", "drones[0].pilot.target",
               "unknown drone");
  expect_error("drones:\n  - tags: [{id: 600, face: front}]\n", "drones[0].tags[0].id", "must be in");
}

TEST(Scenario, MissingFileAndBadYamlFail) {
  EXPECT_THROW(load_scenario_file(kDir + "/does_not_exist.yaml"), config::ConfigError);
  expect_error("drones: [\n", "", "not valid YAML");
}

TEST(Scenario, StructValidationNamesTheField) {
  Scenario s = head_on_scenario();
  s.camera.noise_sigma = -1.0;
  try {
    s.validate();
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("camera.noise_sigma"), std::string::npos);
  }
  Scenario none;
  EXPECT_THROW(none.validate(), std::invalid_argument);
  EXPECT_NO_THROW(head_on_scenario().validate());
  EXPECT_NO_THROW(circle_scenario(8, 3.0).validate());
}

TEST(Scenario, PerDroneTagsAndSizesAreRead) {
  const Scenario s = parse_scenario(
      "drones:\n  - tag_size_m: 0.15\n    tags: [{id: 40, face: back}]\n  - {}\n");
  EXPECT_DOUBLE_EQ(s.drones[0].tag_size_m, 0.15);
  ASSERT_EQ(s.drones[0].tags.size(), 1u);
  EXPECT_EQ(s.drones[0].tags[0].id, 40);
  EXPECT_EQ(s.drones[0].tags[0].face, Face::back);
  EXPECT_EQ(s.drones[1].name, "drone2");
  EXPECT_EQ(s.drones[1].tags[0].id, 4);
  EXPECT_DOUBLE_EQ(s.drones[1].camera_phase, 0.0);  // default: all cameras tick together
  EXPECT_DOUBLE_EQ(parse_scenario("drones:\n  - camera_phase: 0.5\n").drones[0].camera_phase, 0.5);
}

// Every field of two scenarios, compared exactly (a written scenario must read back bit for bit).
void expect_same(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(a.physics_rate_hz, b.physics_rate_hz);
  const DynamicsParams &da = a.dynamics, &db = b.dynamics;
  EXPECT_EQ(da.tilt_max_rad, db.tilt_max_rad);
  EXPECT_EQ(da.attitude_time_constant_s, db.attitude_time_constant_s);
  EXPECT_EQ(da.drag_per_s, db.drag_per_s);
  EXPECT_EQ(da.velocity_gain_per_s, db.velocity_gain_per_s);
  EXPECT_EQ(da.vertical_time_constant_s, db.vertical_time_constant_s);
  EXPECT_EQ(da.vz_max_mps, db.vz_max_mps);
  EXPECT_EQ(da.max_speed_mps, db.max_speed_mps);
  EXPECT_EQ(da.command_timeout_s, db.command_timeout_s);
  EXPECT_EQ(da.actuation_delay_s, db.actuation_delay_s);
  EXPECT_EQ(da.gravity_mps2, db.gravity_mps2);
  EXPECT_EQ(a.gusts.sigma_mps, b.gusts.sigma_mps);
  EXPECT_EQ(a.gusts.correlation_time_s, b.gusts.correlation_time_s);
  const BodyParams &ba = a.body, &bb = b.body;
  EXPECT_EQ(ba.contact.radius_xy_m, bb.contact.radius_xy_m);
  EXPECT_EQ(ba.contact.half_height_m, bb.contact.half_height_m);
  EXPECT_EQ(ba.tag_size_m, bb.tag_size_m);
  EXPECT_EQ(ba.frame_span_m, bb.frame_span_m);
  EXPECT_EQ(ba.frame_thickness_m, bb.frame_thickness_m);
  EXPECT_EQ(ba.body_albedo, bb.body_albedo);
  EXPECT_EQ(ba.frame_albedo, bb.frame_albedo);
  EXPECT_EQ(ba.tag_white_albedo, bb.tag_white_albedo);
  EXPECT_EQ(ba.tag_black_albedo, bb.tag_black_albedo);
  const CameraParams &ca = a.camera, &cb = b.camera;
  EXPECT_EQ(ca.width_px, cb.width_px);
  EXPECT_EQ(ca.height_px, cb.height_px);
  EXPECT_EQ(ca.hfov_deg, cb.hfov_deg);
  EXPECT_EQ(ca.rate_hz, cb.rate_hz);
  EXPECT_EQ(ca.position_body_m, cb.position_body_m);
  EXPECT_EQ(ca.exposure_gain, cb.exposure_gain);
  EXPECT_EQ(ca.blur_sigma_px, cb.blur_sigma_px);
  EXPECT_EQ(ca.noise_sigma, cb.noise_sigma);
  EXPECT_EQ(ca.exposure_time_s, cb.exposure_time_s);
  EXPECT_EQ(ca.background_top, cb.background_top);
  EXPECT_EQ(ca.background_horizon, cb.background_horizon);
  EXPECT_EQ(ca.background_floor, cb.background_floor);
  EXPECT_EQ(ca.backlit_probability, cb.backlit_probability);
  EXPECT_EQ(ca.backlit_glare_min, cb.backlit_glare_min);
  EXPECT_EQ(ca.backlit_glare_max, cb.backlit_glare_max);
  const OdometryParams &oa = a.odometry, &ob = b.odometry;
  EXPECT_EQ(oa.rate_hz, ob.rate_hz);
  EXPECT_EQ(oa.velocity_noise_mps, ob.velocity_noise_mps);
  EXPECT_EQ(oa.velocity_bias_sigma_mps, ob.velocity_bias_sigma_mps);
  EXPECT_EQ(oa.velocity_bias_time_s, ob.velocity_bias_time_s);
  EXPECT_EQ(oa.velocity_scale_sigma, ob.velocity_scale_sigma);
  EXPECT_EQ(oa.vertical_noise_mps, ob.vertical_noise_mps);
  EXPECT_EQ(oa.attitude_noise_rad, ob.attitude_noise_rad);
  EXPECT_EQ(oa.yaw_bias_sigma_rad, ob.yaw_bias_sigma_rad);
  EXPECT_EQ(oa.yaw_bias_time_s, ob.yaw_bias_time_s);
  EXPECT_EQ(oa.altitude_noise_m, ob.altitude_noise_m);
  EXPECT_EQ(oa.magnetic_heading_error_rad, ob.magnetic_heading_error_rad);
  EXPECT_EQ(oa.magnetic_wavelength_m, ob.magnetic_wavelength_m);
  EXPECT_EQ(a.mocap.rate_hz, b.mocap.rate_hz);
  EXPECT_EQ(a.mocap.position_noise_m, b.mocap.position_noise_m);
  EXPECT_EQ(a.mocap.velocity_noise_mps, b.mocap.velocity_noise_mps);
  ASSERT_EQ(a.drones.size(), b.drones.size());
  for (std::size_t i = 0; i < a.drones.size(); ++i) {
    SCOPED_TRACE("drone " + std::to_string(i));
    const DroneSpec &x = a.drones[i], &y = b.drones[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.start_position_m, y.start_position_m);
    EXPECT_EQ(x.start_yaw_rad, y.start_yaw_rad);
    EXPECT_EQ(x.cooperative, y.cooperative);
    EXPECT_EQ(x.tag_size_m, y.tag_size_m);
    EXPECT_EQ(x.camera_phase, y.camera_phase);
    ASSERT_EQ(x.tags.size(), y.tags.size());
    for (std::size_t k = 0; k < x.tags.size(); ++k) {
      EXPECT_EQ(x.tags[k].id, y.tags[k].id);
      EXPECT_EQ(x.tags[k].face, y.tags[k].face);
    }
    const PilotSpec &p = x.pilot, &q = y.pilot;
    EXPECT_EQ(p.type, q.type);
    EXPECT_EQ(p.speed_mps, q.speed_mps);
    EXPECT_EQ(p.direction, q.direction);
    EXPECT_EQ(p.altitude_m, q.altitude_m);
    EXPECT_EQ(p.altitude_gain_per_s, q.altitude_gain_per_s);
    EXPECT_EQ(p.start_time_s, q.start_time_s);
    EXPECT_EQ(p.reaction_time_s, q.reaction_time_s);
    EXPECT_EQ(p.jitter_sigma_mps, q.jitter_sigma_mps);
    EXPECT_EQ(p.jitter_time_s, q.jitter_time_s);
    EXPECT_EQ(p.target, q.target);
    EXPECT_EQ(p.lead_time_s, q.lead_time_s);
    EXPECT_EQ(p.device_index, q.device_index);
    EXPECT_EQ(p.deadzone, q.deadzone);
    EXPECT_EQ(p.expo, q.expo);
    EXPECT_EQ(p.max_speed_mps, q.max_speed_mps);
    EXPECT_EQ(p.max_vz_mps, q.max_vz_mps);
  }
}

TEST(Scenario, WrittenScenarioReadsBackBitForBit) {
  for (const char* f : {"head_on.yaml", "crossing_4.yaml", "noncooperative.yaml", "malicious.yaml",
                        "experiments/head_on.scenario.yaml", "experiments/noncooperative.scenario.yaml",
                        "experiments/error_vs_distance.scenario.yaml"}) {
    SCOPED_TRACE(f);
    Scenario s = load_scenario_file(kDir + "/" + f);
    // As a trial perturbs it: start offsets and speeds that are no short decimals.
    s.seed = 1000000000000007ULL;
    s.drones[0].start_position_m += Vec3(0.1234567890123, -1.0 / 3.0, 1e-7);
    s.drones[0].pilot.speed_mps = 0.7 + 0.0123456789;
    const std::string text = scenario_to_yaml(s);
    const Scenario back = parse_scenario(text, std::string("written ") + f);
    expect_same(s, back);
    EXPECT_EQ(scenario_to_yaml(back), text);
  }
  // Yaws and directions computed, not read from a file: the heading the same, the rest exact.
  Scenario c = circle_scenario(5, 3.0, 9);
  c.camera.backlit_probability = 0.25;
  c.drones[2].cooperative = false;
  c.drones[3].pilot.type = PilotSpec::Type::malicious;
  c.drones[3].pilot.target = "drone1";
  c.drones[4].tags = {{300, Face::back}};
  const Scenario back = parse_scenario(scenario_to_yaml(c));
  for (std::size_t i = 0; i < c.drones.size(); ++i) {  // the same heading (396 deg is written as 36)
    EXPECT_NEAR(std::cos(back.drones[i].start_yaw_rad), std::cos(c.drones[i].start_yaw_rad), 1e-14);
    EXPECT_NEAR(std::sin(back.drones[i].start_yaw_rad), std::sin(c.drones[i].start_yaw_rad), 1e-14);
    EXPECT_LE(std::abs(back.drones[i].start_yaw_rad), 2.0 * kPi);
  }
  Scenario same_yaw = back;
  for (std::size_t i = 0; i < c.drones.size(); ++i) same_yaw.drones[i].start_yaw_rad = c.drones[i].start_yaw_rad;
  expect_same(c, same_yaw);
}

TEST(Scenario, PipelineSectionIsPassedOverAndAnExperimentFileIsRefusedWithTheWayOut) {
  const Scenario s = parse_scenario("drones:\n  - {}\npipeline:\n  time_horizon_s: 2\n  anything: [1, 2]\n");
  EXPECT_EQ(s.drones.size(), 1u);
  expect_error("drones:\n  - {}\npipelin: {}\n", "pipelin", "unknown key");
  expect_error("experiment: {name: x}\ndrones:\n  - {}\n", "experiment", "--write-trial");
}

}  // namespace
}  // namespace orcamesh::world
