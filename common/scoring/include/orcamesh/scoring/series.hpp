#pragma once
// Time series that scoring reads: what motion capture and each drone recorded in one trial.
//
// These are plain value types, filled either by the in-process trial runner or from a
// ground-truth logger database; scoring never cares which. Every sample carries the time its
// data was measured (double seconds, the trial's clock: simulated time in the runner, the
// sample stamps in the mesh). Frames: world (z up) for truth; estimates and corrections are
// in the observing drone's world-aligned axes (z up, heading from its own attitude estimate),
// which equal world axes up to that drone's heading error.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "orcamesh/geometry/geometry.hpp"

namespace orcamesh::scoring {

using geometry::Ellipsoid;
using geometry::Vec3;

/// One motion-capture sample of one drone (true centre position and velocity, world frame).
struct TruthSample {
  double stamp_s = 0.0;
  Vec3 p_world_m = Vec3::Zero();
  Vec3 v_world_mps = Vec3::Zero();
};

/// A drone's true trajectory: samples sorted by strictly increasing stamp.
class Trajectory {
 public:
  Trajectory() = default;
  /// Sorts by stamp; drops (and counts) non-finite samples and repeated stamps.
  explicit Trajectory(std::vector<TruthSample> samples);

  const std::vector<TruthSample>& samples() const { return samples_; }
  bool empty() const { return samples_.empty(); }
  double start_s() const;  ///< first stamp; throws std::logic_error when empty
  double end_s() const;    ///< last stamp; throws std::logic_error when empty
  /// Samples refused at construction (non-finite or duplicate stamps).
  std::size_t rejected() const { return rejected_; }

  /// Linear interpolation of position and velocity at t; nullopt outside [start, end]
  /// (no extrapolation: truth that was not measured is not truth).
  std::optional<TruthSample> at(double t_s) const;

 private:
  std::vector<TruthSample> samples_;
  std::size_t rejected_ = 0;
};

/// Drone `observer`'s estimate of the relative position of drone `target` (p_target -
/// p_observer), as its estimator published it.
struct RelativeEstimate {
  double stamp_s = 0.0;
  std::string target;
  Vec3 p_rel_m = Vec3::Zero();    ///< observer's world-aligned axes
  Vec3 v_rel_mps = Vec3::Zero();  ///< v_target - v_observer, same axes
  /// True when the track was updated by a measurement at this stamp (the tag was seen);
  /// false while the track only coasts on its motion model.
  bool measured = true;
};

/// One avoidance output of a drone for one neighbour (the other drone `target`).
///
/// Two vectors, because the paper's u changes meaning once the drone has left the velocity
/// obstacle (orca::Constraint: u then points INTO the obstacle, the margin to its boundary),
/// while the side the drone is choosing does not:
///  - u_mps: the paper's u, the smallest change of the relative velocity v_self - v_target
///    that puts it on the obstacle's boundary, as the direction in which THIS drone is pushed
///    (it applies a share of u: half with reciprocal responsibility). Meaningful as a
///    correction while in_velocity_obstacle; the non-cooperative halving law is about |u|.
///  - push_mps: how far and in which direction this neighbour's ORCA half-space moves the
///    pilot's preferred velocity, push = max(0, n · (point - v_pref)) n for the half-space
///    { v : n · (v - point) >= 0 } (correction_push()). Zero when the pilot's velocity already
///    satisfies it. Its direction is the outward normal, the side the drone passes on, whether
///    or not its lagging vehicle is still inside the obstacle: the dance rule reads push.
/// Both in the observer's world-aligned axes.
struct Correction {
  double stamp_s = 0.0;
  std::string target;
  Vec3 u_mps = Vec3::Zero();
  Vec3 push_mps = Vec3::Zero();
  bool in_velocity_obstacle = false;
};

/// push = max(0, n · (point - v_pref)) n: the change that the half-space
/// { v : n · (v - point) >= 0 } (n unit) forces on the preferred velocity v_pref.
/// Zero for non-finite input.
Vec3 correction_push(const Vec3& plane_point_mps, const Vec3& plane_normal, const Vec3& v_preferred_mps);

/// One command cycle of a drone: what its pilot asked and what avoidance commanded.
struct CommandSample {
  double stamp_s = 0.0;
  Vec3 v_preferred_mps = Vec3::Zero();
  Vec3 v_command_mps = Vec3::Zero();
};

/// Everything recorded about one drone in one trial.
struct DroneRecord {
  std::string name;  ///< "drone1", ...
  Ellipsoid shape{0.3, 0.2};
  Trajectory truth;
  std::vector<RelativeEstimate> estimates;
  std::vector<Correction> corrections;
  std::vector<CommandSample> commands;
};

/// One trial: every drone of the scenario.
struct TrialRecord {
  std::string scenario;
  std::uint64_t seed = 0;
  std::vector<DroneRecord> drones;

  /// The drone with this name; throws std::out_of_range naming it when absent.
  const DroneRecord& drone(const std::string& name) const;
};

}  // namespace orcamesh::scoring
