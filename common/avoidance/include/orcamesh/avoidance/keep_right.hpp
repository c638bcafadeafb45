#pragma once
// Keep right: a passing rule for near-symmetric encounters, applied by each drone alone from its
// own estimates (no communication), selected by avoidance::Params::passing_rule (pipeline key
// `passing_rule: keep_right`; plain ORCA, the paper's, is the default).
//
// The problem (the paper's Sec. III-C, "reciprocal dance"). ORCA picks the side on which a drone
// passes from where its sensed relative velocity v_ij = v_i - v_j lies with respect to the
// centre line of the velocity obstacle (the line of sight p = p_j - p_i). In a near head-on
// encounter v_ij is close to that line, and the two drones' sensing errors can put their two
// estimates on opposite sides of it: both then swerve to the same true side and are anew on a
// collision course. Plain ORCA cannot prevent this, because the side is decided by the sign of a
// quantity that is within the noise.
//
// The rule. A shared convention replaces that sign: each drone passes the other on its own
// right as seen along its own line of sight (as ships meeting head-on both turn to starboard,
// COLREGs rule 14). With the horizontal line of sight
// a_h = (p_x, p_y, 0) / |(p_x, p_y)|, drone i's right is r_i = a_h × z. Drone j's line of sight
// is -p, so r_j = -r_i: the two drones' choices are opposite in the world from ANY pair of
// estimates whose lines of sight are roughly opposite (they are: |p| is metres, its error
// centimetres to decimetres), whatever their velocity errors. No sign within the noise decides.
//
// How it acts: it only biases the preferred velocity that ORCA receives,
//     v_pref_orca = v_pref + bias_speed_mps · s / max(1, |s| / G),   s = Σ w_j g_j r_j over engaged tracks,
// horizontal, at most bias_speed_mps · G, where g_j >= 1 grows with track j's closing speed c_j
// (g_j = clamp(c_j / closing_ref_mps, 1, max_bias_scale); 1 when closing_ref_mps is 0) and
// G = max(1, max_j w_j g_j): a track whose weight has fallen to 0 no longer raises the cap.
// Started early (the camera sees a drone 5-8 m away, some
// seconds before ORCA's horizon tau makes it a conflict), the two opposite biases give the
// relative velocity a lateral part of up to 2 · G · bias_speed_mps, which puts both drones'
// estimates of v_ij on the same, compatible side of the centre line before ORCA has to choose.
// The weight w_j in [0, 1] stops the drift once the pass is clear on the convention side: with
// m the predicted offset at closest approach (below) and n its normalised distance,
//     w_j = 1                                        when m · r_i > 0 (j would pass on my right),
//     w_j = clamp((target_miss - n) / bias_ramp, 0, 1)  otherwise (j passes on my left),
// so the drones veer only until they are predicted to pass about target_miss apart, and veer
// again if that shrinks. w_j changes the size of the bias, never its side.
// The target (1.25) is below the conflict bound that engages (engage_miss, 1.5), and the bias is
// strong (0.45 m/s at Table I's closing speed), so that the side is set early and the drift is
// over before the pass. Why (issue 15, README "Passing without a dance"; what traces of Table
// I's keep-right dances showed): at the pass the other drone leaves the forward camera's view,
// and in the last frames one drone's track is often corrupted (the other's front tag leaves the image first, its side tag stays and is fused as if
// it marked the centre: a gated jump or a re-initialised, static track) and then coasts. That
// drone's ORCA brakes against a phantom ahead (its push mostly along its own course, with a
// small sideways part to either side). If the other drone is then still drifting under the bias,
// ORCA's reciprocal half-space (through v_i + u/2) holds that drift, its push on the pilot's
// velocity is sideways, and the two pushes can score as a reciprocal dance.
// Aimed at 1.5 with 0.3 m/s, the weight settled inside its ramp and the drift lasted up to the
// closest approach. Measured in process, Table I's 1000 trials (seeds 1-1000): 72 dances (7.2 %)
// aimed at 1.5 with 0.3 m/s, 37 (3.7 %) aimed at 1.25 with 0.45 m/s; no contact either way.
// (ORCA's own tie-break for v_ij exactly on the centre line, orca::side_direction, swerves left;
// it is reached only for an exactly parallel v_ij, which a sensed estimate never is.)
//
// When a track engages (evaluated on every update while it is not engaged; all from this
// drone's estimate of it, p and v_rel predicted to the update time):
//   1. the horizontal line of sight exists: |(p_x, p_y)| >= kMinHorizontalRange_m (a drone
//      straight above or below has no left or right; ORCA alone resolves it);
//   2. the two close in on each other: closing speed -v_rel · p/|p| >= min_closing_mps;
//   3. the closest approach is ahead and near: t* = -p · v_rel / |v_rel|^2 in (0, engage_time_s];
//   4. it is a conflict: the predicted offset at closest approach, m = p + v_rel t*, has a
//      normalised distance below engage_miss in the Minkowski bound of the two ORCA ellipsoids
//      (geometry::normalized_distance; 1 = the ORCA shapes touch): z-elongated shapes make a
//      drone 0.3 m higher still a conflict;
//   5. the convention does not fight the geometry: the other drone is not CLEARLY passing on
//      this drone's right, m · r_i <= clear_side_m + clear_side_sigmas · sigma, where sigma is
//      the standard deviation of m · r_i from the track's covariance (t* held fixed:
//      sigma^2 = r^T (P_pp + t* (P_pv + P_vp) + t*^2 P_vv) r). Passing on the right would then
//      mean crossing the other's path; plain ORCA's side is the geometric one, and both drones
//      see it (the other drone is clearly on the right of both: the mirror image). The more
//      uncertain the estimate, the wider the band in which the convention decides.
// Hysteresis: once engaged, a track stays engaged, whatever its later estimates say about 3.-5.
// (noisy estimates never flip the side, and the drone's own swerve, which moves the predicted
// offset, does not release it), until the encounter is over:
//   - the two have been separating (closing speed <= 0) for release_hold_s without interruption
//     (they have passed; a moment of zero closing speed at the closest approach is not enough), or
//   - the track is no longer in the estimator's set (dropped: the encounter is over for the
//     estimator too).
// After a release the track can engage again only through 1.-5. (a new approach).
// Asymmetric encounters (a clear miss, a clear side, a drone moving away, one far in time) never
// engage: there the rule is plain ORCA, command for command.
//
// Why it cannot cause a collision that plain ORCA would have avoided. The rule changes the
// objective of ORCA's linear program, never its constraints: every neighbour's half-space is
// built exactly as in plain ORCA from the same estimates (orca::orca_constraint does not read the
// preferred velocity), and the speed ball is the same. (a) When their intersection, the ORCA
// set, is non-empty, the command is the point of that set closest to v_pref_orca, so it lies in
// every ORCA half-space. ORCA's reciprocal guarantee (van den Berg et al. 2011: if each agent
// takes any velocity in its own ORCA set, the pair does not collide within tau) holds for every
// velocity of the set, whatever the preferred velocity that selected it, and for any mix of
// drones flying the rule and drones flying plain ORCA, since each one's half-spaces are those of
// plain ORCA. (b) When the ORCA set is empty, the rule is dropped for that update: the program is
// solved again with the pilot's own velocity, so the least-violation fallback is plain ORCA's
// command exactly (AvoidanceCore). So at no update does the rule command a velocity that ORCA's
// own argument would reject where plain ORCA's command would pass it. What the rule does change
// is the trajectory, and with it the later estimates; with estimation errors neither plain ORCA
// nor the rule has a guarantee, and the in-process Monte Carlo (README, "Passing without a dance")
// measures both. The argument needs both drones to run ORCA on each other: against a drone that
// never sees this one (the other's forward camera looks elsewhere), ORCA at responsibility 0.5
// has no guarantee either way, and the rule's bias changes which of those encounters end in
// contact. Measured in the 90 deg crossing, where one drone often never sees the other: fewer
// trials with contact than plain ORCA, but two trials in contact that plain ORCA passed.
//
// Cost to the pilot: while engaged the drone drifts sideways at up to bias_speed_mps · G (0.45 m/s
// up to Table I's closing speed, 0.77 m/s at the fast head-on's 2.4 m/s, at most 0.9 m/s with the
// defaults) until the predicted pass is clear (about half of target_miss times the ORCA width
// each, for two drones flying the rule); its pilot's velocity is commanded again after that, so
// the drone keeps the lateral offset it gained (a scripted straight pilot does not return to its
// line).
//
// Thread-compatible; one rule per AvoidanceCore, called from update() only.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "orcamesh/geometry/geometry.hpp"

namespace orcamesh::avoidance {

using Mat6 = Eigen::Matrix<double, 6, 6>;

/// Which passing rule the avoidance core applies on top of ORCA.
enum class PassingRule {
  kPlain,      ///< the paper's ORCA, nothing added (default)
  kKeepRight,  ///< this header's rule
};
const char* to_string(PassingRule rule);  ///< "plain" | "keep_right"
/// The rule named `name` ("plain" | "keep_right"); nullopt for any other text.
std::optional<PassingRule> passing_rule_from_string(const std::string& name);

/// Parameters of the keep-right rule, validated at construction of the rule.
struct KeepRightParams {
  /// Sideways speed added to the preferred velocity while engaged, m/s, (0, 2], before the growth
  /// with the closing speed (closing_ref_mps). 0.45: with two drones at Table I's closing speed the
  /// relative velocity gets up to 0.9 m/s sideways, and a 0.7 m/s pilot is bent by at most 33 deg
  /// (the growth keeps that angle for faster pilots up to the cap: 0.77 m/s for the fast head-on's
  /// 1.2 m/s pilots). Strong, so that the target offset (target_miss) is reached early and the
  /// drift is over before the pass (above). Until issue 15 it was 0.3, aimed at engage_miss: the
  /// drift then lasted to the closest approach and Table I scored 7.2 % dances in 1000 trials.
  double bias_speed_mps = 0.45;
  /// Engage only for a closest approach at most this far ahead, s, (0, 60]. 6 s: the camera's
  /// range (about 8 m) at the Table I closing speed of 1.4 m/s; twice the ORCA horizon.
  double engage_time_s = 6.0;
  /// Engage only when the predicted normalised distance at closest approach is below this
  /// (1 = the ORCA ellipsoids touch), [1, 10]. 1.5: a drone that would pass half a width clear is
  /// still treated as a conflict.
  double engage_miss = 1.5;
  /// The pass the bias steers for: no bias once the predicted normalised miss on the convention
  /// side is at least this, [1, engage_miss]. 1.25: a quarter of the ORCA width clear of the
  /// ORCA ellipsoids touching, so that the pilots' own velocities are outside each other's
  /// velocity obstacle and the drift ends before the pass (above); below the conflict bound
  /// engage_miss, so an engaged encounter that is already that clear is held (its side fixed)
  /// without drifting.
  double target_miss = 1.25;
  /// Width of the weight's ramp below target_miss (normalised distance), (0, 5]: full bias up to
  /// a predicted normalised miss of target_miss - bias_ramp on the convention side.
  double bias_ramp = 0.25;
  /// Engage only when closing at least this fast, m/s, (0, 10].
  double min_closing_mps = 0.2;
  /// "Clearly on my right": the predicted lateral offset beyond this plus clear_side_sigmas of
  /// its standard deviation, m, [0, 5].
  double clear_side_m = 0.15;
  /// See clear_side_m, [0, 10].
  double clear_side_sigmas = 2.0;
  /// Separating for this long ends an encounter, s, (0, 10].
  double release_hold_s = 0.5;
  /// Closing speed at which the bias starts to grow, m/s, 0 (off) or (0, 10]: a track closing
  /// at c > closing_ref_mps gets bias_speed_mps · min(c / closing_ref_mps, max_bias_scale), so
  /// the lateral offset the bias builds before the pass (bias × time to closest approach, and
  /// that time shrinks as 1 / c) is kept at faster closing speeds. 1.4: Table I's closing speed
  /// (two drones at 0.7 m/s), so the Table I encounter keeps about bias_speed_mps (its noisy
  /// estimates close a little faster or slower) while the fast head-on (2.4 m/s) gets 1.71 times
  /// that (measured: README, "Passing without a dance"). 0: the bias is bias_speed_mps at every
  /// closing speed (the rule as first measured).
  double closing_ref_mps = 1.4;
  /// The largest growth of the bias with closing speed, [1, 5].
  double max_bias_scale = 2.0;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Below this horizontal range the line of sight has no left or right (m).
inline constexpr double kMinHorizontalRange_m = 0.05;

/// One tracked drone as the rule sees it: this drone's estimate, predicted to the update time.
struct EncounterEstimate {
  const std::string* drone = nullptr;  ///< the track's name (not owned; valid during the call)
  geometry::Vec3 p_rel_m = geometry::Vec3::Zero();    ///< p_j - p_i, world-aligned axes
  geometry::Vec3 v_rel_mps = geometry::Vec3::Zero();  ///< v_j - v_i
  const Mat6* covariance = nullptr;    ///< of (p_rel, v_rel); not owned; valid during the call
};

/// What the rule decided at one update.
struct KeepRightOutput {
  geometry::Vec3 bias_mps = geometry::Vec3::Zero();  ///< added to the preferred velocity; z = 0
  /// Per input estimate, in input order: engaged now.
  std::vector<bool> engaged;
  std::uint64_t new_engagements = 0;  ///< tracks that engaged at this update
};

class KeepRightRule {
 public:
  /// own_shape, other_shape: the ORCA ellipsoids (avoidance::Params shape, other_shape).
  /// Throws std::invalid_argument for bad params.
  KeepRightRule(KeepRightParams params, geometry::Ellipsoid own_shape, geometry::Ellipsoid other_shape);
  const KeepRightParams& params() const { return params_; }

  /// The bias for time now_s from this update's estimates (every track of the set; inputs
  /// finite, covariance diagonal >= 0: AvoidanceCore has checked them). Tracks missing from
  /// `estimates` are released. now_s must not go backwards between calls.
  KeepRightOutput update(double now_s, std::span<const EncounterEstimate> estimates);

  /// True when the track of `drone` is engaged (after the latest update).
  bool engaged(const std::string& drone) const;

  /// The side this drone passes `p_rel` on under the convention: normalize(a_h × z), the right
  /// of the horizontal line of sight; zero when |(p_x, p_y)| < kMinHorizontalRange_m. Odd in
  /// p_rel: right_of(-p) = -right_of(p).
  static geometry::Vec3 right_of(const geometry::Vec3& p_rel_m);

 private:
  struct Encounter {
    std::string drone;
    bool engaged = false;
    std::optional<double> separating_since_s;  // engaged and separating since
    bool seen = false;                         // in the latest update's estimates
  };
  bool engages(const EncounterEstimate& e) const;
  double weight(const EncounterEstimate& e) const;
  double bias_scale(const EncounterEstimate& e) const;  // g_j (above)
  Encounter& encounter(const std::string& drone);

  KeepRightParams params_;
  geometry::Ellipsoid bound_;  // Minkowski bound of the two ORCA shapes
  std::vector<Encounter> encounters_;
};

}  // namespace orcamesh::avoidance
