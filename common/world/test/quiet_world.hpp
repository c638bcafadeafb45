#pragma once
// Test scenarios of the world's tests.

#include "orcamesh/world/scenario.hpp"

namespace orcamesh::world::testing {

// One drone, no gusts and no odometry errors: the ideal vehicle of the model.
inline Scenario quiet_single() {
  Scenario s;
  s.gusts.sigma_mps = 0.0;
  s.odometry.velocity_bias_sigma_mps = 0.0;
  s.odometry.velocity_scale_sigma = 0.0;
  s.odometry.yaw_bias_sigma_rad = 0.0;
  s.odometry.magnetic_heading_error_rad = 0.0;
  DroneSpec d;
  d.name = "drone1";
  d.tags = default_tags(0);
  s.drones.push_back(d);
  return s;
}

}  // namespace orcamesh::world::testing
