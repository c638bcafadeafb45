#include "orcamesh/orca/orca.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace orcamesh::orca {

namespace {

// Relative threshold below which v_ij counts as parallel to p_rel (the head-on rule).
constexpr double kParallelRel = 1e-9;
// Squared lengths below this count as zero for unit-scale directions.
constexpr double kTinySq = 1e-18;

bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

void SolverParams::validate() const {
  // Below a microsecond p/dt overflows in the colliding branch: refuse rather than return NaN.
  if (!std::isfinite(time_step_s) || time_step_s < 1e-6) {
    throw std::invalid_argument("SolverParams.time_step_s: must be finite and >= 1e-6, got " +
                                std::to_string(time_step_s));
  }
  if (!std::isfinite(active_tolerance_mps) || active_tolerance_mps < 0.0) {
    throw std::invalid_argument("SolverParams.active_tolerance_mps: must be finite and >= 0, got " +
                                std::to_string(active_tolerance_mps));
  }
}

Vec3 side_direction(const Vec3& p) {
  const double len = p.norm();
  if (!(len > 0.0)) {
    return Vec3::UnitY();  // no odd choice exists for p = 0
  }
  const Vec3 a = p / len;
  const Vec3 zc = Vec3::UnitZ().cross(a);
  if (zc.squaredNorm() > 1e-12) {
    return zc.normalized();
  }
  return Vec3::UnitX().cross(a).normalized();
}

namespace {

// Sphere ORCA geometry in (possibly scaled) coordinates: fills branch, normal n, u.
struct SphereGeometry {
  Branch branch;
  bool side_rule;
  Vec3 n;
  Vec3 u;
};

SphereGeometry sphere_geometry(const Vec3& p, const Vec3& v, double R, double tau, double dt) {
  const double dist_sq = p.squaredNorm();
  const double R_sq = R * R;
  SphereGeometry g{Branch::kCone, false, Vec3::UnitX(), Vec3::Zero()};

  if (dist_sq <= R_sq) {
    // Colliding: leave the overlap within one step (cut-off sphere of horizon dt).
    g.branch = Branch::kColliding;
    const Vec3 w = v - p / dt;
    const double w_len = w.norm();
    if (w_len * w_len > kTinySq * std::max(1.0, v.squaredNorm())) {
      g.n = w / w_len;
      g.u = (R / dt - w_len) * g.n;
    } else {
      g.side_rule = true;
      g.n = side_direction(p);
      g.u = (R / dt) * g.n;
    }
    return g;
  }

  const Vec3 w = v - p / tau;
  const double w_sq = w.squaredNorm();
  const double w_dot_p = w.dot(p);
  if (w_dot_p < 0.0 && w_dot_p * w_dot_p > R_sq * w_sq) {
    // Nearest boundary point on the front cap of the cut-off sphere.
    g.branch = Branch::kCutoffSphere;
    const double w_len = std::sqrt(w_sq);
    g.n = w / w_len;
    g.u = (R / tau - w_len) * g.n;
    return g;
  }

  // Nearest boundary point on the cone's side. (The degenerate w = 0, v at the cut-off centre,
  // lands here because w·p = 0; it is R/tau from both cap and cone, and v is on the axis, so
  // the side rule picks the direction.)
  const double dist = std::sqrt(dist_sq);
  const Vec3 axis = p / dist;
  const double sin_a = R / dist;
  const double cos_a = std::sqrt(std::max(0.0, 1.0 - sin_a * sin_a));
  const Vec3 radial = v - v.dot(axis) * axis;
  const double radial_len = radial.norm();
  Vec3 radial_dir;
  if (radial_len > kParallelRel * v.norm() && radial_len > 0.0) {
    radial_dir = radial / radial_len;
  } else {
    g.side_rule = true;
    radial_dir = side_direction(p);
  }
  g.branch = Branch::kCone;
  g.n = -sin_a * axis + cos_a * radial_dir;
  g.u = -v.dot(g.n) * g.n;
  return g;
}

}  // namespace

Constraint orca_constraint(const AgentState& self, const Neighbor& nb, double time_step_s) {
  Constraint c;
  c.id = nb.id;
  const Vec3 v_ij = -nb.v_rel_mps;

  const bool spheres = self.shape.radius_xy_m == self.shape.half_height_m &&
                       nb.shape.radius_xy_m == nb.shape.half_height_m;
  double R = 0.0;
  double zs = 1.0;  // z scale of S
  if (spheres) {
    R = self.shape.radius_xy_m + nb.shape.radius_xy_m;
  } else {
    const Ellipsoid m = geometry::minkowski_bound(self.shape, nb.shape);
    R = m.radius_xy_m;
    zs = m.radius_xy_m / m.half_height_m;
  }

  Vec3 p = nb.p_rel_m;
  Vec3 v = v_ij;
  if (zs != 1.0) {
    p.z() *= zs;
    v.z() *= zs;
  }
  const SphereGeometry g = sphere_geometry(p, v, R, self.time_horizon_s, time_step_s);
  c.branch = g.branch;
  c.side_rule_used = g.side_rule;

  Vec3 n = g.n;
  Vec3 u = g.u;
  if (zs != 1.0) {
    n.z() *= zs;  // S n'
    n.normalize();
    u.z() /= zs;  // S^-1 u'
  }
  c.u_mps = u;
  c.plane.normal = n;
  c.plane.point_mps = self.velocity_mps + nb.responsibility * u;
  // Inside the VO exactly when the correction points outward (along the outward normal).
  c.in_velocity_obstacle = g.u.dot(g.n) > 0.0;
  return c;
}

// ---------------------------------------------------------------------------------------------
// Linear programs. Half-spaces are kept as (n, b): n·v >= b with |n| = 1.
namespace {

struct HalfSpace {
  Vec3 n;
  double b;
};

// Below these the line is taken as parallel to a plane / two planes as parallel.
constexpr double kParallelDenSq = 1e-14;
constexpr double kParallelCrossSq = 1e-14;
// Round-off slack of the programs, m/s per max(1, r): a half-space counts as met when it is
// violated by at most slack = kSlackPerSpeed * max(1, r). Many planes can pass through one
// point exactly (every cone-branch plane of a static neighbour taken at responsibility 1/2 is
// n·v >= n·v_i / 2, so they all contain v_i / 2), and that point is often the optimum. Without
// a slack, round-off there turns "on the plane" into "violated by 1e-17" and a one-point
// interval into an empty one, and the program reports a false infeasibility (issue 13).
// 1e-10 m/s is far above double round-off of unit-scale velocities (1e-15) and far below
// anything a vehicle can act on.
constexpr double kSlackPerSpeed = 1e-10;

enum class Goal { kClosestTo, kFurthestAlong };

// On the line x(t) = p0 + t d (|d| = 1) inside the ball and half-spaces [0, count), each met
// to within `slack`: the best point for the goal. False when that set is empty.
template <Goal goal>
bool solve_on_line(const HalfSpace* hs, std::size_t count, const Vec3& p0, const Vec3& d, double r,
                   double slack, const Vec3& target, Vec3& result) {
  const double pd = p0.dot(d);
  const double disc = pd * pd + r * r - p0.squaredNorm();
  // Line tangent to the ball within slack: distance from the origin <= r + slack.
  if (disc < -slack * (2.0 * r + slack)) {
    return false;  // the line misses the speed ball
  }
  const double root = std::sqrt(std::max(0.0, disc));
  double t_lo = -pd - root;
  double t_hi = -pd + root;
  for (std::size_t k = 0; k < count; ++k) {
    const double den = hs[k].n.dot(d);
    const double num = hs[k].b - hs[k].n.dot(p0);  // violation of k along the whole line if parallel
    if (den * den <= kParallelDenSq) {
      if (num > slack) {
        return false;  // parallel and the whole line is outside
      }
      continue;
    }
    const double t = num / den;
    if (den > 0.0) {
      t_lo = std::max(t_lo, t);
    } else {
      t_hi = std::min(t_hi, t);
    }
  }
  double t = 0.0;
  const bool crossed = t_lo > t_hi;
  if (crossed) {
    // Crossed bounds. Either the set is empty or it is a single point (several planes through
    // one point of the line) that round-off has split: take the middle and keep it only if it
    // meets everything within slack.
    t = 0.5 * (t_lo + t_hi);
    const Vec3 x = p0 + t * d;
    if (x.squaredNorm() > (r + slack) * (r + slack)) {
      return false;
    }
    for (std::size_t k = 0; k < count; ++k) {
      if (hs[k].b - hs[k].n.dot(x) > slack) {
        return false;
      }
    }
  } else if constexpr (goal == Goal::kFurthestAlong) {
    t = target.dot(d) > 0.0 ? t_hi : t_lo;
  } else {
    t = std::clamp(d.dot(target - p0), t_lo, t_hi);
  }
  result = p0 + t * d;
  if (disc < 0.0 || crossed) {
    // Accepted within slack of the ball: the speed limit itself is kept exactly.
    const double len_sq = result.squaredNorm();
    if (len_sq > r * r) {
      result *= r / std::sqrt(len_sq);
    }
  }
  return true;
}

// On the boundary plane of half-space i, inside the ball and half-spaces [0, i) (within slack).
template <Goal goal>
bool solve_on_plane(const HalfSpace* hs, std::size_t i, double r, double slack, const Vec3& target,
                    Vec3& result) {
  const Vec3& n = hs[i].n;
  const double b = hs[i].b;
  if (b > r + slack) {
    return false;  // the plane misses the speed ball (b < -r: the ball is inside, never violated)
  }
  const Vec3 centre = std::min(b, r) * n;  // b in (r, r + slack]: the tangent point
  const double disc_r_sq = std::max(0.0, r * r - b * b);  // squared radius of the disc plane ∩ ball
  Vec3 x;
  if constexpr (goal == Goal::kFurthestAlong) {
    const Vec3 along = target - target.dot(n) * n;
    const double along_sq = along.squaredNorm();
    x = along_sq > kTinySq ? Vec3(centre + std::sqrt(disc_r_sq / along_sq) * along) : centre;
  } else {
    x = target + (b - n.dot(target)) * n;
    if (x.squaredNorm() > r * r) {
      const Vec3 off = x - centre;
      x = centre + std::sqrt(disc_r_sq / off.squaredNorm()) * off;
    }
  }
  for (std::size_t k = 0; k < i; ++k) {
    if (hs[k].n.dot(x) >= hs[k].b - slack) {
      continue;
    }
    // x violates k: the optimum is on the line where planes i and k meet.
    const Vec3 c = hs[k].n.cross(n);
    const double c_sq = c.squaredNorm();
    if (c_sq <= kParallelCrossSq) {
      return false;  // parallel: k excludes all of plane i
    }
    const Vec3 d = c / std::sqrt(c_sq);
    const Vec3 in_plane = d.cross(n);  // in plane i, orthogonal to the line
    const double lambda = (hs[k].b - hs[k].n.dot(centre)) / hs[k].n.dot(in_plane);
    const Vec3 p0 = centre + lambda * in_plane;
    if (!solve_on_line<goal>(hs, k, p0, d, r, slack, target, x)) {
      return false;
    }
  }
  result = x;
  return true;
}

// Incremental 3-D program over hs[0, count), half-spaces met within slack. Returns the index of
// the first half-space that made it infeasible (result then satisfies [0, index)), or count on
// success.
// (The goal is a template parameter so that each program is a separate function with one
// caller, inlined there: the feasible path is the hot one.)
template <Goal goal>
std::size_t solve_3d(const HalfSpace* hs, std::size_t count, double r, double slack, const Vec3& target,
                     Vec3& result) {
  if constexpr (goal == Goal::kFurthestAlong) {
    result = r * target;  // target is a unit direction here
  } else if (target.squaredNorm() > r * r) {
    result = target.normalized() * r;
  } else {
    result = target;
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (hs[i].n.dot(result) >= hs[i].b - slack) {
      continue;
    }
    Vec3 x = result;
    if (!solve_on_plane<goal>(hs, i, r, slack, target, x)) {
      return i;
    }
    result = x;
  }
  return count;
}

// Minimises max_k (b_k - n_k·v) over the ball, starting from `result`, which satisfies
// [0, begin). For each half-space i more violated than the current worst, the new optimum
// has i as the most violated one: maximise n_i·v subject to "k no more violated than i",
// (n_k - n_i)·v >= b_k - b_i, for every k < i.
void solve_min_violation(const HalfSpace* hs, std::size_t count, std::size_t begin, double r, double slack,
                         std::vector<HalfSpace>& scratch, Vec3& result) {
  double worst = 0.0;
  for (std::size_t i = begin; i < count; ++i) {
    if (hs[i].b - hs[i].n.dot(result) <= worst + slack) {
      continue;
    }
    scratch.clear();
    for (std::size_t k = 0; k < i; ++k) {
      const Vec3 m = hs[k].n - hs[i].n;
      const double m_len = m.norm();
      if (m_len * m_len <= kParallelCrossSq) {
        continue;  // same normal: their violations differ by a constant, i stays the worst
      }
      scratch.push_back({m / m_len, (hs[k].b - hs[i].b) / m_len});
    }
    Vec3 x = result;
    if (solve_3d<Goal::kFurthestAlong>(scratch.data(), scratch.size(), r, slack, hs[i].n, x) == scratch.size()) {
      result = x;
    }
    // else: floating-point failure of a program that is feasible in exact arithmetic (the
    // current result is in its feasible set); keep the current result.
    worst = std::max(worst, hs[i].b - hs[i].n.dot(result));
  }
}

struct LpScratch {
  std::vector<HalfSpace> hs;
  std::vector<HalfSpace> projected;
  std::vector<HalfSpace> held;  // hold_vertical_velocity: the two vertical half-spaces, then hs
};

LpScratch& lp_scratch() {
  thread_local LpScratch s;
  return s;
}

LpResult solve_halfspaces(const std::vector<HalfSpace>& hs, double r, const Vec3& preferred,
                          std::vector<HalfSpace>& projected) {
  LpResult out;
  const double slack = kSlackPerSpeed * std::max(1.0, r);
  const std::size_t fail = solve_3d<Goal::kClosestTo>(hs.data(), hs.size(), r, slack, preferred, out.velocity_mps);
  out.feasible = fail == hs.size();
  if (!out.feasible) {
    solve_min_violation(hs.data(), hs.size(), fail, r, slack, projected, out.velocity_mps);
  }
  return out;
}

}  // namespace

LpResult solve_velocity(std::span<const Plane> planes, double max_speed_mps, const Vec3& preferred_mps) {
  LpScratch& s = lp_scratch();
  s.hs.clear();
  for (const Plane& p : planes) {
    s.hs.push_back({p.normal, p.normal.dot(p.point_mps)});
  }
  return solve_halfspaces(s.hs, max_speed_mps, preferred_mps, s.projected);
}

// ---------------------------------------------------------------------------------------------

Solver::Solver(SolverParams params) : params_(params) { params_.validate(); }

Outcome Solver::compute(const AgentState& self, std::span<const Neighbor> neighbors) const {
  Outcome out;
  compute(self, neighbors, out);
  return out;
}

namespace {

bool refuse(Outcome& out, std::string reason) {
  out.status = Status::kRefused;
  out.refusal_reason = std::move(reason);
  out.new_velocity_mps = Vec3::Zero();
  out.feasible = false;
  out.largest_violation_mps = 0.0;
  out.constraints.clear();
  return false;
}

bool shape_ok(const Ellipsoid& e) { return finite_positive(e.radius_xy_m) && finite_positive(e.half_height_m); }

bool validate_inputs(const AgentState& self, std::span<const Neighbor> neighbors, Outcome& out) {
  if (!self.velocity_mps.allFinite()) return refuse(out, "self.velocity_mps: not finite");
  if (!self.preferred_velocity_mps.allFinite()) return refuse(out, "self.preferred_velocity_mps: not finite");
  if (!shape_ok(self.shape)) return refuse(out, "self.shape: semi-axes must be finite and > 0");
  if (!std::isfinite(self.max_speed_mps) || self.max_speed_mps < 0.0) {
    return refuse(out, "self.max_speed_mps: must be finite and >= 0");
  }
  if (!std::isfinite(self.time_horizon_s) || self.time_horizon_s < 1e-6) {
    return refuse(out, "self.time_horizon_s: must be finite and >= 1e-6");
  }
  for (std::size_t j = 0; j < neighbors.size(); ++j) {
    const Neighbor& nb = neighbors[j];
    const char* bad = nullptr;
    if (!nb.p_rel_m.allFinite()) {
      bad = "p_rel_m: not finite";
    } else if (!nb.v_rel_mps.allFinite()) {
      bad = "v_rel_mps: not finite";
    } else if (!shape_ok(nb.shape)) {
      bad = "shape: semi-axes must be finite and > 0";
    } else if (!(nb.responsibility > 0.0 && nb.responsibility <= 1.0)) {
      bad = "responsibility: must be in (0, 1]";
    }
    if (bad != nullptr) {
      std::string reason = "neighbors[";
      reason += std::to_string(j);
      reason += "].";
      reason += bad;
      return refuse(out, std::move(reason));
    }
  }
  return true;
}

}  // namespace

void Solver::compute(const AgentState& self, std::span<const Neighbor> neighbors, Outcome& out) const {
  if (!validate_inputs(self, neighbors, out)) {
    return;
  }
  out.refusal_reason.clear();
  out.constraints.clear();
  LpScratch& s = lp_scratch();
  s.hs.clear();
  for (const Neighbor& nb : neighbors) {
    Constraint c = orca_constraint(self, nb, params_.time_step_s);
    s.hs.push_back({c.plane.normal, c.plane.normal.dot(c.plane.point_mps)});
    out.constraints.push_back(c);
  }
  LpResult lp;
  out.vertical_held = false;
  if (self.hold_vertical_velocity && !s.hs.empty()) {
    // The slice v_z = c of the ORCA set first (header); its two half-spaces first in the order.
    const double c = std::clamp(self.preferred_velocity_mps.z(), -self.max_speed_mps, self.max_speed_mps);
    s.held.clear();
    s.held.push_back({Vec3::UnitZ(), c});
    s.held.push_back({-Vec3::UnitZ(), -c});
    s.held.insert(s.held.end(), s.hs.begin(), s.hs.end());
    Vec3 v = Vec3::Zero();
    const double slack = kSlackPerSpeed * std::max(1.0, self.max_speed_mps);
    if (solve_3d<Goal::kClosestTo>(s.held.data(), s.held.size(), self.max_speed_mps, slack,
                                   self.preferred_velocity_mps, v) == s.held.size()) {
      lp.velocity_mps = v;
      lp.feasible = true;
      out.vertical_held = true;
    }
  }
  if (!out.vertical_held && self.hold_vertical_velocity && self.hold_vertical_always && !s.hs.empty()) {
    // The slice is empty: the least violation within it (header). On the plane v_z = c a
    // half-space n·v >= b is the half-plane n_xy·v_xy >= b - n_z c; lifted to a vertical
    // half-space of unit normal it is solved as a 3-D program in a ball of radius
    // sqrt(r² - c²), whose answer's horizontal part is the slice's answer (a vertical
    // half-space does not depend on v_z). A half-space with n_xy ~ 0 is the same everywhere
    // on the slice: nothing in the plane changes its violation, so it is left out.
    const double r = self.max_speed_mps;
    const double c = std::clamp(self.preferred_velocity_mps.z(), -r, r);
    s.held.clear();
    for (const HalfSpace& h : s.hs) {
      const Vec3 nxy(h.n.x(), h.n.y(), 0.0);
      const double len = nxy.norm();
      if (len < 1e-9) continue;
      s.held.push_back({nxy / len, (h.b - h.n.z() * c) / len});
    }
    const double r_xy = std::sqrt(std::max(0.0, r * r - c * c));
    const double slack = kSlackPerSpeed * std::max(1.0, r);
    const Vec3 target(self.preferred_velocity_mps.x(), self.preferred_velocity_mps.y(), 0.0);
    Vec3 v = Vec3::Zero();
    const std::size_t fail = solve_3d<Goal::kClosestTo>(s.held.data(), s.held.size(), r_xy, slack, target, v);
    if (fail != s.held.size()) solve_min_violation(s.held.data(), s.held.size(), fail, r_xy, slack, s.projected, v);
    lp.velocity_mps = Vec3(v.x(), v.y(), c);
    lp.feasible = false;  // the 3-D ORCA set has no point in the slice
    out.vertical_held = true;
  } else if (!out.vertical_held) {
    lp = solve_halfspaces(s.hs, self.max_speed_mps, self.preferred_velocity_mps, s.projected);
  }
  out.new_velocity_mps = lp.velocity_mps;
  out.feasible = lp.feasible;
  out.status = lp.feasible ? Status::kFeasible : Status::kInfeasible;
  double worst = 0.0;
  for (Constraint& c : out.constraints) {
    c.violation_mps = c.plane.normal.dot(c.plane.point_mps - out.new_velocity_mps);
    c.active = c.violation_mps >= -params_.active_tolerance_mps;
    worst = std::max(worst, c.violation_mps);
  }
  // Feasible: any positive violation is round-off of a satisfied constraint.
  out.largest_violation_mps = lp.feasible ? 0.0 : worst;
  // Guard of the "result is finite" contract (inputs were checked; this catches overflow).
  if (!out.new_velocity_mps.allFinite() || !std::isfinite(out.largest_violation_mps)) {
    refuse(out, "non-finite result (inputs too extreme for double precision)");
  }
}

}  // namespace orcamesh::orca
