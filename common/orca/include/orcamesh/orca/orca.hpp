#pragma once
// 3-D Optimal Reciprocal Collision Avoidance (ORCA) for one agent.
//
// Sources: J. van den Berg, S. J. Guy, M. Lin, D. Manocha, "Reciprocal n-body collision
// avoidance", ISRR 2011 (the truncated velocity obstacle, the ORCA half-space, the linear
// programs), and section III of the orcamesh paper (../shared/paper: u, responsibility, the
// non-cooperative exponential convergence, the reciprocal dance u_i·u_j > 0).
//
// ---------------------------------------------------------------------------------------------
// Model (SI units, world-aligned axes, z up)
//
// Agent i has velocity v_i and preferred velocity v_pref. For each neighbour j the caller gives
// p_rel = p_j - p_i and v_rel = v_j - v_i (the project's relative-state convention). The ORCA
// geometry works with the paper's relative velocity v_ij = v_i - v_j = -v_rel.
//
// Spheres. With combined radius R = r_i + r_j, time horizon tau and time step dt:
//   VO^tau = { v : exists t in (0, tau] with |t v - p_rel| < R }
//          = the cone with apex 0 around p_rel (half-angle asin(R/|p_rel|)), cut off by the
//            sphere of centre p_rel/tau and radius R/tau.
//   u is the smallest change of v_ij that puts it on the boundary of VO^tau (the paper's u);
//   n is the outward normal of that boundary at the nearest point. The ORCA half-space of i is
//     { v : n · (v - (v_i + share·u)) >= 0 },  share = the neighbour's responsibility.
//   Branches (Branch below):
//     kCutoffSphere  w = v_ij - p_rel/tau points at the front cap of the cut-off sphere, i.e.
//                    w·p_rel < 0 and (w·p_rel)^2 > R^2 |w|^2:
//                    n = w/|w|, u = (R/tau - |w|) n.
//     kCone          otherwise, and |p_rel| > R: nearest point on the cone's side. With the
//                    axis a = p_rel/|p_rel|, the radial part r = v_ij - (v_ij·a) a, r^ = r/|r|,
//                    sin(alpha) = R/|p_rel|, the outward normal of the cone's side in the plane
//                    (a, r^) is n = -sin(alpha) a + cos(alpha) r^, and u = -(v_ij·n) n.
//     kColliding     |p_rel| <= R (already overlapping): resolved within one time step, i.e.
//                    the cut-off sphere of the step: w = v_ij - p_rel/dt, n = w/|w|,
//                    u = (R/dt - |w|) n.
//   Head-on (degenerate) rule. When v_ij is parallel to p_rel (|r| <= 1e-9 |v_ij|), the
//   nearest point of the cone is a whole circle and RVO2-3D divides 0 by 0 (the neighbour is
//   silently dropped). Here r^ is replaced by a fixed side direction
//     s(p) = normalize(z × p)            when p is not vertical (|z × p^| > 1e-6),
//     s(p) = normalize(x × p)            otherwise,
//   v_ij exactly at the cut-off centre (w = 0) is on the axis too and is handled by the same
//   rule in the cone branch (it is R/tau from the cap and the cone alike); in the colliding
//   branch, w = 0 gives n = s(p), u = (R/dt) s(p).
//   s is odd, s(-p) = -s(p), so the two agents of a symmetric encounter (p and -p, v_ij and
//   -v_ij) get u_i = -u_j: both swerve to their own left as seen facing each other (z up), and
//   the reciprocal guarantee holds. u has the same length as in the neighbouring non-degenerate
//   cases, so the new relative velocity is on the boundary of VO^tau: the collision is avoided.
//   Constraint::side_rule_used tells when it applied. (p_rel = 0 exactly has no odd choice: s
//   falls back to +y for both agents; documented, not symmetric.)
//
// Ellipsoids. Each agent is a z-aligned ellipsoid (radius_xy, half_height). The pair collides
// when p_rel(t) lies inside the Minkowski sum of the two shapes, which
// geometry::minkowski_bound(E_i, E_j) = (R, H) contains (exactly equal for the same aspect
// ratio, in particular identical drones). Let S = diag(1, 1, R/H). Then
//   |S x| < R  <=>  x inside (R, H),
// and S is linear, so VO^tau(ellipsoid) = S^-1 VO'^tau where VO' is the sphere VO above built
// from p' = S p_rel, v' = S v_ij and radius R. The ORCA plane is built in the scaled space
// (n', u') and mapped back: a plane maps to a plane,
//   n'·(S v - q') >= 0  <=>  (S n')·v - n'·q' >= 0,
// so n = S n' / |S n'|, point = v_i + share · S^-1 u', and u = S^-1 u' (the smallest change in
// the scaled metric; it still takes v_ij exactly to the boundary of the ellipsoid VO). The
// linear program is then solved in the original velocity space (the speed ball is not
// scaled). Because the bound contains the true Minkowski sum the half-space never admits a
// relative velocity that the true ellipsoid geometry says collides within tau (conservative),
// and for identical shapes it is the exact ORCA half-space. minkowski_bound is symmetric, so
// agent j builds the mirror constraint and the reciprocal guarantee carries over.
//
// The new velocity. The closest velocity to v_pref inside the speed ball |v| <= max_speed
// and all half-spaces (incremental 3-D linear program, order of the neighbours as given).
// When that is empty, the velocity in the speed ball that minimises the largest violation
//   max_j (n_j · (point_j - v))        (the "4-D" program over (v, delta)).
//
// Holding the vertical velocity (AgentState::hold_vertical_velocity; off by default, the paper's
// ORCA). The program above is solved first with two more half-spaces, v_z >= c and v_z <= c,
// c = v_pref_z clamped to the speed ball: the velocity closest to v_pref among those of the ORCA
// set whose vertical component is the preferred one, i.e. the agent avoids in its horizontal
// plane. Only when that slice of the ORCA set is empty is the full 3-D program solved (as above),
// so the agent climbs or descends only when avoiding in the plane is impossible.
// Why: cameras that look sideways lose a drone that is above or below (in the simulator a drone
// 0.4 m below another at 1.3 m never decodes its tags, even one facing it), and the tall ORCA
// ellipsoid makes the 3-D optimum climb and descend in a crowd; the pair then loses sight of
// each other and drifts into contact (issue 15).
// Why this cannot cause a collision that plain ORCA would have avoided: the held velocity meets
// every ORCA half-space and the speed ball, so it is a point of the same ORCA set, and ORCA's
// reciprocal guarantee (each agent's new velocity in its half-space => no collision within tau)
// holds for any point of that set, not only for the one closest to v_pref. When the slice is
// empty the answer is exactly plain ORCA's. Its limit: the held velocity is no closer to v_pref
// than the 3-D optimum (longer detours in the plane), and when the whole ORCA set is empty the
// least-violation velocity is plain ORCA's, with plain ORCA's lack of guarantee.
//
// In the plane always (AgentState::hold_vertical_always, with hold_vertical_velocity): when the
// slice is empty the answer is the velocity of the slice, within the speed ball, that minimises
// the largest violation of the half-spaces restricted to it (each measured in the plane,
// n_xy·v_xy >= b - n_z c normalised by |n_xy|), instead of the 3-D program's: the agent never
// climbs or descends to avoid. Why: in the eight-drone swap kept level (issue 15) every contact
// left was a pair that had left the plane this way when the crowd's slice was empty, and then
// lost each other's tags (0.25-0.6 m apart in height at about 1 m). Its cost: where the 3-D set
// is not empty but the slice is, it gives up a velocity that meets every half-space (plain
// ORCA's guarantee) for one that does not; both answers lie outside some neighbour's half-space
// when the whole set is empty. Outcome::vertical_held is then true and Outcome::feasible false.
// Measured: in that swap it gave more contacts, not fewer (7 trials in 800 against 3; issue 15,
// tests/experiments/results_scale/level_1000/planar/): in the crowd's centre the plane alone has
// no room, and pairs that tracked each other well touched. Off by default; not recommended.
// ---------------------------------------------------------------------------------------------

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "orcamesh/geometry/geometry.hpp"

namespace orcamesh::orca {

using geometry::Ellipsoid;
using geometry::Vec3;

/// The agent whose new velocity is computed. Positions are not needed (neighbours are given
/// relative to it).
struct AgentState {
  Vec3 velocity_mps = Vec3::Zero();            ///< current velocity v_i, world axes
  Vec3 preferred_velocity_mps = Vec3::Zero();  ///< v_pref (pilot / goal), world axes
  Ellipsoid shape{0.5, 0.5};                   ///< own ellipsoid; sphere: radius_xy == half_height
  double max_speed_mps = 1.0;                  ///< radius of the speed ball, finite, >= 0
  double time_horizon_s = 3.0;                 ///< tau, finite, >= 1e-6 s
  /// Avoid in the horizontal plane when the ORCA set allows it (header: "Holding the vertical
  /// velocity"); false: the paper's 3-D ORCA.
  bool hold_vertical_velocity = false;
  /// With hold_vertical_velocity: also when the slice is empty, the least violation within the
  /// slice instead of the 3-D program's (header: "In the plane always"); the agent never climbs
  /// or descends to avoid.
  bool hold_vertical_always = false;
};

/// One neighbour j as agent i sees it.
struct Neighbor {
  Vec3 p_rel_m = Vec3::Zero();    ///< p_j - p_i, world axes
  Vec3 v_rel_mps = Vec3::Zero();  ///< v_j - v_i, world axes
  Ellipsoid shape{0.5, 0.5};      ///< j's ellipsoid
  /// Share of the avoidance that i takes, in (0, 1]. 0.5: reciprocal (the paper); 1.0: j is
  /// non-cooperative (i takes it all).
  double responsibility = 0.5;
  std::uint64_t id = 0;  ///< caller's label, echoed in the Constraint
};

/// Which part of the truncated velocity obstacle's boundary the constraint was built from.
enum class Branch { kCutoffSphere, kCone, kColliding };

/// An ORCA half-space: admissible velocities v satisfy normal · (v - point_mps) >= 0.
struct Plane {
  Vec3 point_mps = Vec3::Zero();
  Vec3 normal = Vec3::UnitX();  ///< unit length
};

/// What the solver did with one neighbour.
struct Constraint {
  std::uint64_t id = 0;        ///< Neighbor::id
  Branch branch = Branch::kCone;
  bool side_rule_used = false;  ///< the head-on / degenerate side rule chose the direction
  Plane plane;
  /// The paper's u: the smallest change of v_ij = v_i - v_j that leaves the VO (points out of
  /// it when v_ij is inside; into it when outside, then it is the margin to the boundary).
  Vec3 u_mps = Vec3::Zero();
  /// The current v_ij is inside the truncated velocity obstacle: avoidance is needed. In the
  /// colliding branch (already overlapping): v_ij would not end the overlap within one step.
  bool in_velocity_obstacle = false;
  /// The chosen velocity lies on (or, infeasible, beyond) this plane: it binds the result.
  bool active = false;
  /// normal · (point - v_new): > 0 when the chosen velocity violates this half-space.
  double violation_mps = 0.0;
};

enum class Status {
  kFeasible,    ///< every half-space and the speed ball are satisfied
  kInfeasible,  ///< no such velocity: the one minimising the largest violation was chosen
  kRefused,     ///< bad input (NaN/inf, invalid shape or parameter): nothing was solved
};

/// The result of one computation. After kRefused, new_velocity_mps is zero (hover) and
/// constraints is empty; it must not be mistaken for an avoidance result (check status).
struct Outcome {
  Status status = Status::kRefused;
  std::string refusal_reason;  ///< names the offending field when kRefused
  Vec3 new_velocity_mps = Vec3::Zero();
  bool feasible = false;              ///< status == kFeasible
  double largest_violation_mps = 0.0;  ///< max(0, max over constraints of violation_mps)
  std::vector<Constraint> constraints;  ///< one per neighbour, in input order
  /// hold_vertical_velocity only: the answer kept the preferred vertical velocity (the plane's
  /// slice of the ORCA set was not empty, or hold_vertical_always). False otherwise.
  bool vertical_held = false;
};

/// Solver parameters, validated at construction.
struct SolverParams {
  /// dt of the control loop, s, finite, >= 1e-6: an overlap is resolved within one time step.
  double time_step_s = 0.125;
  /// Tolerance for Constraint::active, m/s, finite, >= 0.
  double active_tolerance_mps = 1e-9;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Builds the ORCA constraint for one neighbour (no validation: the caller has checked the
/// inputs are finite and the shapes valid). Fills id, branch, side_rule_used, plane, u_mps,
/// in_velocity_obstacle; active and violation_mps are left for the solver.
Constraint orca_constraint(const AgentState& self, const Neighbor& neighbor, double time_step_s);

/// Result of solve_velocity.
struct LpResult {
  Vec3 velocity_mps = Vec3::Zero();
  bool feasible = false;
};

/// The linear programs alone: the velocity closest to preferred_mps in |v| <= max_speed_mps and
/// every half-space, or (infeasible) the one minimising the largest violation. Inputs must be
/// finite, normals unit length, max_speed_mps >= 0.
/// Round-off: a half-space counts as met when violated by at most 1e-10 m/s · max(1,
/// max_speed_mps) (many planes through one point, as the cone planes of static neighbours at
/// responsibility 1/2 all are through v_i/2, must not read as infeasible); |v| <= max_speed_mps
/// holds to rounding (a tangency accepted within the slack is pulled back onto the ball). Both answers equal the exact optimum within 1e-6 m/s for well-conditioned
/// inputs (orca_test's OrcaLpOptimality tests, against independent solutions).
LpResult solve_velocity(std::span<const Plane> planes, double max_speed_mps, const Vec3& preferred_mps);

/// The side direction s(p) of the head-on rule (unit, odd in p; see the header comment).
Vec3 side_direction(const Vec3& p);

/// ORCA for one agent.
class Solver {
 public:
  explicit Solver(SolverParams params = {});
  const SolverParams& params() const { return params_; }

  /// Validates every input (finite vectors, valid shapes, max_speed >= 0, tau > 0,
  /// responsibility in (0, 1]); on bad input returns kRefused without solving.
  Outcome compute(const AgentState& self, std::span<const Neighbor> neighbors) const;
  /// Same, reusing `out`'s storage (no allocation once its capacity suffices).
  void compute(const AgentState& self, std::span<const Neighbor> neighbors, Outcome& out) const;

 private:
  SolverParams params_;
};

}  // namespace orcamesh::orca
