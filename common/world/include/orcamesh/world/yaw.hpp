#pragma once
// The vehicle's yaw-rate loop: the flight controller turns the drone at a commanded yaw rate
// (the AR.Drone takes a yaw-rate stick, "control_yaw", as its fourth axis). With no yaw-rate
// command ever given the yaw is held at its start value, as before the loop existed.
//
// Model (per physics step h, t = the world's time):
//   r*  = the newest yaw-rate command, clamped to +-max_rate_radps; 0 when it is older than
//         command_timeout_s (either way) or none was given
//   r  += (r* - r) (1 - exp(-h / time_constant_s))      yaw rate, rad/s (first order)
//   yaw += r h                                          wrapped to (-pi, pi]
// The velocity loop keeps flying the world-frame velocity command whatever the heading: it
// maps the command into the heading frame with the drone's own heading estimate (world.hpp),
// so a pilot's course in the world frame is kept while the drone turns to look around.

#include <cstdint>
#include <string>

namespace orcamesh::world {

struct YawParams {
  /// Largest commanded yaw rate (rad/s), (0, 6]. AR.Drone SDK control_yaw default 100 deg/s.
  double max_rate_radps = 1.75;
  /// First-order time constant of the yaw rate towards its command (s), (0, 2]. Assumption:
  /// as quick as the attitude loop's roll and pitch, 0.1 s.
  double time_constant_s = 0.1;
  /// Throws std::invalid_argument naming "yaw.<field>".
  void validate() const;
};

/// One vehicle's yaw-rate loop (above). Value type; deterministic.
class YawLoop {
 public:
  /// Takes a yaw-rate command measured at stamp_s; false (nothing changes) for a non-finite
  /// value or stamp.
  bool command(double stamp_s, double yaw_rate_radps);
  /// Advances the loop by one physics step h at world time t_s, turning yaw_rad; returns the
  /// yaw rate of the step. Does nothing (returns 0) while no command was ever taken.
  double step(const YawParams& p, double command_timeout_s, double t_s, double h, double& yaw_rad);
  bool engaged() const { return engaged_; }
  double rate_radps() const { return rate_radps_; }

 private:
  bool engaged_ = false;
  double cmd_radps_ = 0.0;
  double cmd_stamp_s_ = 0.0;
  double rate_radps_ = 0.0;
};

}  // namespace orcamesh::world
