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

}  // namespace
}  // namespace orcamesh::world
