#pragma once
// The middleware-free core of the avoidance service: one drone's safe velocity command.
//
// Inputs (world-aligned axes, z up; every sample carries its measurement stamp, double s):
//   - own velocity v_i (odometry),
//   - the pilot's preferred velocity,
//   - the estimator's relative states: per tracked drone j, p_rel = p_j - p_i,
//     v_rel = v_j - v_i, their 6x6 covariance, a coasting flag and the track age.
// update(now_s) returns the command and a status. Time is the caller's (sample stamps and
// now_s); the wall clock is never read, so the mesh and the simulated trial runner behave
// alike.
//
// Failsafes (pure logic, checked in this order; the first that applies sets the mode):
//   1. no preferred velocity yet, or the latest is older than preferred_deadline_s
//        -> kHoverNoPreferred: command zero velocity (hover);
//   2. no own velocity yet, or older than odometry_deadline_s
//        -> kHoverNoOdometry: hover (ORCA needs v_i);
//   3. no relative states yet, or the latest set is older than relative_deadline_s
//        -> kHoverStaleRelative: hover (the drone cannot tell whether anybody is near);
//   4. the ORCA solver refused its input (cannot happen after the checks below; kept as a
//      guard) -> kHoverSolverRefused: hover.
//   Otherwise kAvoiding: the ORCA velocity for every track, coasting tracks included (a
//   coasting track is a drone the camera lost a moment ago; it still constrains).
// Passing rule (Params::passing_rule): kPlain is the paper's ORCA. kKeepRight (keep_right.hpp)
// adds a sideways bias to the preferred velocity that ORCA receives in near-symmetric
// encounters; the half-spaces are the same, and when the ORCA set is empty the update is solved
// again with the pilot's velocity, so the command is then plain ORCA's (keep_right.hpp says why
// this cannot cause a collision plain ORCA would have avoided). Decision::preferred_velocity_mps
// stays the pilot's (what the dance criterion measures the half-spaces' push against);
// Decision::orca_preferred_velocity_mps is what ORCA was asked.
// Params::avoid_in_plane: ORCA's answer keeps the preferred vertical velocity whenever some
// velocity of the ORCA set does (Decision::vertical_held), for sideways-looking cameras that
// lose drones above and below (issue 15); the half-spaces are the same. With
// Params::avoid_in_plane_always the command keeps it always (Decision::feasible is then false
// whenever no velocity of the ORCA set has it).
// Params::coasting_margin_sigmas: a camera loses a drone that comes close above or below it
// (issue 15), and the coasted track drifts (its covariance grows). ORCA then avoids that track
// with other_shape grown by k = coasting_margin_sigmas standard deviations of the track's
// predicted position: radius_xy by k·σ_xy (σ_xy² the larger eigenvalue of the horizontal 2x2
// block), half_height by k·σ_z, each growth at most coasting_margin_max_m. The growth is then
// scaled down, both semi-axes alike, until the predicted offset lies on or outside the grown
// Minkowski bound: an uncertain track is given a wider berth, but is never turned into a
// contact that ORCA would resolve within one time step (an escape at up to max speed). A
// track already inside the fixed bound keeps the fixed shape. Tracked (measured) drones keep
// other_shape: their uncertainty is the camera's, which Table I's figures already include.
// NeighborStatus::margin_m reports the growth applied to radius_xy.
// Bad input: a sample with a non-finite stamp or vector, or an absurd magnitude
// (|v| > max_abs_velocity_mps, |p_rel| > max_abs_position_m), a non-finite or negative age or
// covariance diagonal, is counted and dropped — the whole sample, also for relative states: a
// set with one bad track is refused whole (each bad track counted in dropped_bad_tracks, the set
// in dropped_bad_relative), because dropping only that track would turn a nearby drone into
// "nobody there"; the previous set stays, and if bad sets persist it goes stale -> hover. This
// is also what the mesh's validator does with such a sample; a sample older than the latest accepted one of its kind is counted and
// dropped (out of order). Nothing non-finite reaches the solver; the command is always finite.
// "Older than the deadline" is |now_s - stamp| > deadline: a stamp far in the future (a broken
// clock) is stale too.
// Relative positions are predicted, with their own v_rel, to when the command takes effect:
// the states' stamp plus the vehicle's actuation_delay_s, or now_s if that has passed
// (p_rel + v_rel·lead). So a decision depends on the data and not on when it was made, within
// the vehicle's actuation budget; the keep-right rule's clock is that instant too.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "orcamesh/avoidance/keep_right.hpp"
#include "orcamesh/geometry/geometry.hpp"
#include "orcamesh/orca/orca.hpp"

namespace orcamesh::avoidance {

using geometry::Ellipsoid;
using geometry::Vec3;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// Parameters (defaults: Parrot AR.Drone 2.0-like), validated at construction.
struct Params {
  Ellipsoid shape{0.45, 0.9};           ///< own ORCA ellipsoid, m (radius_xy, half_height), > 0
  Ellipsoid other_shape{0.45, 0.9};     ///< assumed for every other drone, m, > 0
  double max_speed_mps = 2.0;           ///< speed ball, (0, 50]
  double time_horizon_s = 3.0;          ///< tau, (0, 60]
  double time_step_s = 1.0 / 30.0;      ///< control period: overlaps resolved within it, (0, 1]
  double responsibility = 0.5;          ///< share of each avoidance taken, (0, 1]
  double preferred_deadline_s = 0.3;    ///< pilot is >= 10 Hz; older -> hover, (0, 10]
  double odometry_deadline_s = 0.2;     ///< odometry is 60 Hz; older -> hover, (0, 10]
  double relative_deadline_s = 0.3;     ///< camera 30 Hz; older -> hover, (0, 10]
  double max_abs_velocity_mps = 20.0;   ///< larger velocities are absurd (dropped), > 0
  double max_abs_position_m = 500.0;    ///< larger relative positions are absurd, > 0
  /// The vehicle acts on a command this long after its stamp (world::DynamicsParams::
  /// actuation_delay_s), s, [0, 1].
  double actuation_delay_s = 0.0;
  PassingRule passing_rule = PassingRule::kPlain;  ///< plain ORCA (the paper) or keep right
  /// Avoid in the horizontal plane whenever the ORCA set allows it, climbing or descending only
  /// when it does not (orca::AgentState::hold_vertical_velocity; orca.hpp says why this cannot
  /// cause a collision plain ORCA would have avoided). false: the paper's 3-D ORCA.
  bool avoid_in_plane = false;
  /// Never leave the plane: also when the ORCA set has no velocity with the preferred v_z, the
  /// least violation within that plane (orca::AgentState::hold_vertical_always; orca.hpp gives
  /// its cost). Implies avoid_in_plane.
  bool avoid_in_plane_always = false;
  /// A coasting track's ellipsoid grows by its position uncertainty (see the header):
  /// coasting_margin_sigmas standard deviations, [0, 10]; 0 (default): the paper's fixed shape.
  double coasting_margin_sigmas = 0.0;
  double coasting_margin_max_m = 0.3;   ///< largest growth of each semi-axis, m, [0, 10]
  KeepRightParams keep_right;           ///< used when passing_rule == kKeepRight (validated always)

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

struct VelocitySample {
  double stamp_s = 0.0;
  Vec3 v_world_mps = Vec3::Zero();
};

struct RelativeTrack {
  std::string drone;                     ///< the other drone's name
  Vec3 p_rel_world_m = Vec3::Zero();     ///< p_j - p_i
  Vec3 v_rel_world_mps = Vec3::Zero();   ///< v_j - v_i
  Mat6 covariance = Mat6::Identity();    ///< of (p_rel, v_rel)
  bool coasting = false;                 ///< predicted only, no recent detection
  double age_s = 0.0;                    ///< since the last detection, >= 0
};

struct RelativeStates {
  double stamp_s = 0.0;  ///< time the states refer to
  std::vector<RelativeTrack> tracks;
  /// Bit c set: camera c of the rig cannot see, by its own images (estimation::Snapshot::
  /// blind_cameras). Read only by the gaze (gaze.hpp, GazeParams::image_blindness).
  std::uint32_t blind_cameras = 0;
};

enum class Mode { kAvoiding, kHoverNoPreferred, kHoverNoOdometry, kHoverStaleRelative, kHoverSolverRefused };

/// Per neighbour, what ORCA did (for the status topic and the dance criterion u_i·u_j > 0).
struct NeighborStatus {
  std::string drone;
  bool coasting = false;
  orca::Constraint constraint;  ///< plane, u (correction of v_i - v_j), active, violation
  bool keep_right = false;      ///< the keep-right rule is engaged for this drone
  double margin_m = 0.0;        ///< coasting_margin_sigmas: growth of radius_xy, m (0: none)
};

struct Decision {
  double stamp_s = 0.0;                 ///< now_s of update()
  Mode mode = Mode::kHoverNoPreferred;
  Vec3 cmd_velocity_mps = Vec3::Zero();  ///< always finite; zero in every hover mode
  Vec3 preferred_velocity_mps = Vec3::Zero();  ///< what the pilot asked (zero if none)
  /// The preferred velocity ORCA was given: the pilot's plus the passing rule's bias (equal to
  /// the pilot's with plain ORCA, when no track is engaged, and when the ORCA set was empty);
  /// zero in every hover mode.
  Vec3 orca_preferred_velocity_mps = Vec3::Zero();
  bool feasible = false;                ///< ORCA found a velocity meeting every constraint
  bool vertical_held = false;           ///< avoid_in_plane: the command kept the preferred v_z
  double largest_violation_mps = 0.0;   ///< when infeasible
  std::vector<NeighborStatus> neighbors;  ///< empty in hover modes
};

struct Counters {
  std::uint64_t odometry_accepted = 0, preferred_accepted = 0, relative_accepted = 0;
  std::uint64_t dropped_bad_odometry = 0, dropped_bad_preferred = 0, dropped_bad_relative = 0;
  std::uint64_t dropped_bad_tracks = 0;       ///< single tracks dropped from accepted sets
  std::uint64_t dropped_out_of_order = 0;     ///< any kind
  std::uint64_t updates = 0, hovers = 0, infeasible = 0;
  /// avoid_in_plane: updates with a track whose command had to leave the preferred v_z.
  std::uint64_t vertical_released = 0;
  std::uint64_t keep_right_engagements = 0;   ///< tracks the keep-right rule engaged for
};

class AvoidanceCore {
 public:
  explicit AvoidanceCore(Params params = {});
  const Params& params() const { return params_; }

  /// Each returns true when the sample was accepted (else it was counted and dropped).
  bool on_odometry(const VelocitySample& own);
  bool on_preferred(const VelocitySample& preferred);
  bool on_relative_states(const RelativeStates& states);

  /// The command for time now_s (finite; see the failsafes above).
  Decision update(double now_s);

  const Counters& counters() const { return counters_; }

 private:
  bool velocity_ok(const VelocitySample& s) const;
  bool track_ok(const RelativeTrack& t) const;
  /// other_shape, grown for a coasting track (Params::coasting_margin_sigmas).
  Ellipsoid neighbor_shape(const RelativeTrack& t, const Vec3& p_rel_m) const;

  Params params_;
  orca::Solver solver_;
  std::optional<KeepRightRule> keep_right_;  // set when params_.passing_rule == kKeepRight
  std::vector<EncounterEstimate> encounter_scratch_;
  std::optional<VelocitySample> own_;
  std::optional<VelocitySample> preferred_;
  std::optional<RelativeStates> relative_;
  Counters counters_;
  std::vector<orca::Neighbor> scratch_;
  orca::Outcome outcome_;
};

const char* to_string(Mode mode);

}  // namespace orcamesh::avoidance
