// Analytic, property and bad-input tests of the ORCA core.
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "orcamesh/orca/orca.hpp"
#include "orcamesh/orca/simulation.hpp"

namespace orcamesh::orca {
namespace {

constexpr double kTol = 1e-9;

AgentState sphere_agent(double radius, double tau, double max_speed = 10.0) {
  AgentState a;
  a.shape = {radius, radius};
  a.time_horizon_s = tau;
  a.max_speed_mps = max_speed;
  return a;
}

// Neighbour j with p_rel and the paper's relative velocity v_ij = v_i - v_j (self velocity 0,
// so v_rel = v_j - v_i = -v_ij).
Neighbor neighbor_vij(const Vec3& p_rel, const Vec3& v_ij, double radius, double share = 0.5) {
  Neighbor n;
  n.p_rel_m = p_rel;
  n.v_rel_mps = -v_ij;
  n.shape = {radius, radius};
  n.responsibility = share;
  return n;
}

// Smallest over t in [0, tau] of the normalized distance of p - t v in ellipsoid e (1 = touch).
double min_normalized_distance(const Vec3& p, const Vec3& v, const Ellipsoid& e, double tau) {
  const Vec3 s(1.0 / e.radius_xy_m, 1.0 / e.radius_xy_m, 1.0 / e.half_height_m);
  const Vec3 ps = p.cwiseProduct(s);
  const Vec3 vs = v.cwiseProduct(s);
  const double vv = vs.squaredNorm();
  const double t = vv > 0.0 ? std::clamp(ps.dot(vs) / vv, 0.0, tau) : 0.0;
  return (ps - t * vs).norm();
}

// ---------------------------------------------------------------------------------------------
// Geometric branches (spheres)

TEST(OrcaConstraint, GivenVelocityOutsideTowardsCutoffCapWhenBuiltThenCutoffSphereBranchWithMarginU) {
  // R = 2, tau = 2: cut-off sphere centre p/tau = (5,0,0), radius 1. v_ij = (2,0,0) is 3 from it.
  const AgentState self = sphere_agent(1.0, 2.0);
  const Constraint c = orca_constraint(self, neighbor_vij({10, 0, 0}, {2, 0, 0}, 1.0), 0.1);
  EXPECT_EQ(c.branch, Branch::kCutoffSphere);
  EXPECT_FALSE(c.in_velocity_obstacle);
  EXPECT_FALSE(c.side_rule_used);
  EXPECT_NEAR((c.plane.normal - Vec3(-1, 0, 0)).norm(), 0.0, kTol);
  EXPECT_NEAR((c.u_mps - Vec3(2, 0, 0)).norm(), 0.0, kTol);  // 2 m/s short of the cap
  EXPECT_NEAR((c.plane.point_mps - Vec3(1, 0, 0)).norm(), 0.0, kTol);
}

TEST(OrcaConstraint, GivenVelocityInsideCutoffSphereWhenBuiltThenUReachesCapSurface) {
  const AgentState self = sphere_agent(1.0, 2.0);
  const Vec3 v(4.5, 0.0, 0.3);  // 0.583 from the centre (5,0,0), inside radius 1
  const Constraint c = orca_constraint(self, neighbor_vij({10, 0, 0}, v, 1.0), 0.1);
  EXPECT_EQ(c.branch, Branch::kCutoffSphere);
  EXPECT_TRUE(c.in_velocity_obstacle);
  const Vec3 w = v - Vec3(5, 0, 0);
  EXPECT_NEAR((c.plane.normal - w.normalized()).norm(), 0.0, kTol);
  EXPECT_NEAR((v + c.u_mps - Vec3(5, 0, 0)).norm(), 1.0, kTol);  // on the cap
  EXPECT_NEAR(min_normalized_distance({10, 0, 0}, v + c.u_mps, {2.0, 2.0}, 2.0), 1.0, 1e-9);
}

TEST(OrcaConstraint, GivenVelocityInsideConeBeyondCapWhenBuiltThenConeBranchUOrthogonalToGenerator) {
  const AgentState self = sphere_agent(1.0, 2.0);
  const Vec3 p(10, 0, 0);
  const Vec3 v(6, 1, 0);  // w = (1,1,0): w·p > 0, so the cone's side is nearest
  const Constraint c = orca_constraint(self, neighbor_vij(p, v, 1.0), 0.1);
  EXPECT_EQ(c.branch, Branch::kCone);
  EXPECT_TRUE(c.in_velocity_obstacle);
  const double sin_a = 0.2;
  const double cos_a = std::sqrt(1.0 - sin_a * sin_a);
  const Vec3 n_expected(-sin_a, cos_a, 0.0);
  EXPECT_NEAR((c.plane.normal - n_expected).norm(), 0.0, kTol);
  const double depth = -v.dot(n_expected);
  EXPECT_NEAR((c.u_mps - depth * n_expected).norm(), 0.0, kTol);
  // v + u lies on the cone: the angle to the axis is the half-angle.
  const Vec3 on = v + c.u_mps;
  EXPECT_NEAR(on.normalized().dot(p.normalized()), cos_a, 1e-12);
  EXPECT_NEAR(min_normalized_distance(p, on, {2.0, 2.0}, 2.0), 1.0, 1e-9);
}

TEST(OrcaConstraint, GivenVelocityOutsideConeWhenBuiltThenUPointsIntoTheObstacle) {
  const AgentState self = sphere_agent(1.0, 2.0);
  const Constraint c = orca_constraint(self, neighbor_vij({10, 0, 0}, {6, 3, 0}, 1.0), 0.1);
  EXPECT_EQ(c.branch, Branch::kCone);
  EXPECT_FALSE(c.in_velocity_obstacle);
  EXPECT_LT(c.u_mps.dot(c.plane.normal), 0.0);
  // The current velocity (0) satisfies its own plane: nothing to avoid.
  EXPECT_GE(c.plane.normal.dot(Vec3::Zero() - c.plane.point_mps), 0.0);
}

TEST(OrcaConstraint, GivenOverlappingAgentsWhenBuiltThenCollidingBranchSeparatesWithinOneStep) {
  const AgentState self = sphere_agent(1.0, 5.0);
  const double dt = 0.1;
  // Centres 1 m apart, combined radius 2, at rest.
  const Constraint c = orca_constraint(self, neighbor_vij({1, 0, 0}, {0, 0, 0}, 1.0), dt);
  EXPECT_EQ(c.branch, Branch::kColliding);
  EXPECT_TRUE(c.in_velocity_obstacle);
  // w = -p/dt = (-10,0,0); u = (R/dt - |w|) w^ = (-10,0,0): relative speed 20 m/s away, so after
  // dt the centres are 1 + 20*0.1 = 3 >= 2 apart... with both taking half: v_ij = -u => 2 m apart.
  EXPECT_NEAR((c.u_mps - Vec3(-10, 0, 0)).norm(), 0.0, kTol);
  EXPECT_NEAR((c.plane.normal - Vec3(-1, 0, 0)).norm(), 0.0, kTol);
  const Vec3 v_new = c.u_mps;  // full relative correction
  EXPECT_NEAR((Vec3(1, 0, 0) - dt * v_new).norm(), 2.0, 1e-12);
}

TEST(OrcaConstraint, GivenResponsibilityOneWhenBuiltThenPlaneThroughFullCorrection) {
  AgentState self = sphere_agent(1.0, 2.0);
  self.velocity_mps = Vec3(0.5, 0.0, 0.0);
  Neighbor nb = neighbor_vij({10, 0, 0}, {4.5, 0, 0.3}, 1.0, 1.0);
  nb.v_rel_mps = Vec3(0.5, 0, 0) - Vec3(4.5, 0, 0.3);  // v_ij = (4.5,0,0.3) with v_i = (0.5,0,0)
  const Constraint c = orca_constraint(self, nb, 0.1);
  EXPECT_NEAR((c.plane.point_mps - (self.velocity_mps + c.u_mps)).norm(), 0.0, kTol);
  nb.responsibility = 0.5;
  const Constraint half = orca_constraint(self, nb, 0.1);
  EXPECT_NEAR((half.plane.point_mps - (self.velocity_mps + 0.5 * half.u_mps)).norm(), 0.0, kTol);
}

// ---------------------------------------------------------------------------------------------
// Head-on: v_ij exactly parallel to p_rel

TEST(OrcaHeadOn, GivenExactHeadOnWhenBuiltThenFiniteDeterministicSideAndLeavesTheObstacle) {
  const AgentState self = sphere_agent(1.0, 5.0);
  const Vec3 p(10, 0, 0);
  const Vec3 v(3, 0, 0);
  const Constraint c = orca_constraint(self, neighbor_vij(p, v, 1.0), 0.1);
  EXPECT_TRUE(c.side_rule_used);
  EXPECT_EQ(c.branch, Branch::kCone);
  ASSERT_TRUE(c.plane.normal.allFinite());
  ASSERT_TRUE(c.u_mps.allFinite());
  EXPECT_TRUE(c.in_velocity_obstacle);
  EXPECT_GT(c.plane.normal.y(), 0.0);  // side s = z x p^ = +y: swerve to the own left
  EXPECT_NEAR(c.plane.normal.z(), 0.0, kTol);
  EXPECT_NEAR(c.u_mps.norm(), 3.0 * 0.2, 1e-12);  // |v| sin(alpha)
  // v + u on the boundary; a little further is outside the velocity obstacle.
  EXPECT_NEAR(min_normalized_distance(p, v + c.u_mps, {2.0, 2.0}, 5.0), 1.0, 1e-9);
  EXPECT_GT(min_normalized_distance(p, v + 1.001 * c.u_mps, {2.0, 2.0}, 5.0), 1.0);
  // Deterministic: the same again.
  const Constraint again = orca_constraint(self, neighbor_vij(p, v, 1.0), 0.1);
  EXPECT_EQ(again.u_mps, c.u_mps);
}

TEST(OrcaHeadOn, GivenMirroredHeadOnWhenBuiltByBothThenCorrectionsAreOpposite) {
  const AgentState self = sphere_agent(1.0, 5.0);
  const Vec3 p(6, -2, 1);
  const Vec3 v = 0.7 * p;
  const Constraint ci = orca_constraint(self, neighbor_vij(p, v, 1.0), 0.1);
  const Constraint cj = orca_constraint(self, neighbor_vij(-p, -v, 1.0), 0.1);
  EXPECT_TRUE(ci.side_rule_used);
  EXPECT_TRUE(cj.side_rule_used);
  EXPECT_NEAR((ci.u_mps + cj.u_mps).norm(), 0.0, 1e-12);  // u_i = -u_j: no dance
  EXPECT_LT(ci.u_mps.dot(cj.u_mps), 0.0);
}

TEST(OrcaHeadOn, GivenVerticalHeadOnWhenBuiltThenFallbackSideIsFiniteAndHorizontal) {
  const AgentState self = sphere_agent(1.0, 5.0);
  const Constraint c = orca_constraint(self, neighbor_vij({0, 0, 10}, {0, 0, 4}, 1.0), 0.1);
  EXPECT_TRUE(c.side_rule_used);
  ASSERT_TRUE(c.u_mps.allFinite());
  EXPECT_NEAR(side_direction({0, 0, 10}).dot(Vec3(0, -1, 0)), 1.0, 1e-12);  // x × z = -y
  EXPECT_NEAR((side_direction({0, 0, -10}) + side_direction({0, 0, 10})).norm(), 0.0, 1e-12);
}

TEST(OrcaHeadOn, GivenVelocityAtCutoffCentreWhenBuiltThenSideRuleGivesUOfLengthRadiusOverTau) {
  const AgentState self = sphere_agent(1.0, 2.0);
  const Constraint c = orca_constraint(self, neighbor_vij({10, 0, 0}, {5, 0, 0}, 1.0), 0.1);
  EXPECT_TRUE(c.side_rule_used);
  EXPECT_NEAR(c.u_mps.norm(), 1.0, 1e-12);  // R / tau
  EXPECT_NEAR(min_normalized_distance({10, 0, 0}, Vec3(5, 0, 0) + c.u_mps, {2.0, 2.0}, 2.0), 1.0, 1e-9);
}

TEST(OrcaHeadOn, GivenCoincidentCentresAtRestWhenBuiltThenFiniteCollidingCorrection) {
  const AgentState self = sphere_agent(1.0, 2.0);
  const Constraint c = orca_constraint(self, neighbor_vij({0, 0, 0}, {0, 0, 0}, 1.0), 0.1);
  EXPECT_EQ(c.branch, Branch::kColliding);
  EXPECT_TRUE(c.side_rule_used);
  EXPECT_NEAR(c.u_mps.norm(), 20.0, 1e-12);  // R / dt
}

Simulation head_on_pair(double half_gap_m, double speed_mps) {
  SolverParams params;
  params.time_step_s = 0.1;
  Simulation sim(params);
  for (double side : {-1.0, 1.0}) {
    SimAgent a;
    a.position_m = Vec3(side * half_gap_m, 0, 0);
    a.velocity_mps = Vec3(-side * speed_mps, 0, 0);  // exactly towards each other
    a.preferred_velocity_mps = a.velocity_mps;
    a.shape = {1.0, 1.0};
    a.max_speed_mps = 2.0;
    a.time_horizon_s = 5.0;
    a.neighbor_dist_m = 50.0;
    sim.add_agent(a);
  }
  return sim;
}

TEST(OrcaHeadOn, GivenExactHeadOnInConeBranchWhenSimulatedThenTheySwerveAndPassWithoutOverlap) {
  // 8 m apart closing at 4 m/s with tau = 5: v_ij lies on the cone's axis (the reference's 0/0).
  Simulation sim = head_on_pair(4.0, 2.0);
  double min_sep = 1e9;
  for (int k = 0; k < 100; ++k) {
    min_sep = std::min(min_sep, sim.step());
    for (const auto& a : sim.agents()) ASSERT_TRUE(a.velocity_mps.allFinite());
  }
  EXPECT_GE(min_sep, 2.0 - 1e-6);
  EXPECT_GT(sim.agents()[0].position_m.x(), 4.0);  // they got past each other
  EXPECT_LT(sim.agents()[1].position_m.x(), -4.0);
  // Each swerved to its own left (z up): agent 0 flies +x, so towards +y; agent 1 towards -y.
  EXPECT_GT(sim.agents()[0].position_m.y(), 0.0);
  EXPECT_LT(sim.agents()[1].position_m.y(), 0.0);
}

TEST(OrcaHeadOn, GivenExactHeadOnFarApartWhenSimulatedThenTheySlowDownOnTheAxisWithoutOverlap) {
  // Far apart, v_ij points at the cut-off cap: the nearest exit is straight back (slowing down),
  // as in RVO2-3D; with a pilot insisting on the axis the pair creeps to contact but never
  // overlaps.
  Simulation sim = head_on_pair(20.0, 1.0);
  double min_sep = 1e9;
  for (int k = 0; k < 400; ++k) min_sep = std::min(min_sep, sim.step());
  EXPECT_GE(min_sep, 2.0 - 1e-6);
  EXPECT_LT(sim.agents()[0].position_m.x(), -1.0);
}

// ---------------------------------------------------------------------------------------------
// Linear programs

// Half-space normal·(v - point) >= 0.
Plane plane(const Vec3& normal, const Vec3& point) { return Plane{point, normal}; }

TEST(OrcaLinearProgram, GivenNoPlanesWhenPreferredOutsideSpeedBallThenClampedToBall) {
  const LpResult r = solve_velocity({}, 2.0, Vec3(3, 4, 0));
  EXPECT_TRUE(r.feasible);
  EXPECT_NEAR((r.velocity_mps - Vec3(1.2, 1.6, 0)).norm(), 0.0, kTol);
}

TEST(OrcaLinearProgram, GivenOnePlaneWhenPreferredViolatesThenProjectedOntoPlane) {
  const Plane p = plane({0, 1, 0}, {0, 1, 0});  // v_y >= 1
  const LpResult r = solve_velocity(std::span<const Plane>(&p, 1), 5.0, Vec3(2, -1, 1));
  EXPECT_TRUE(r.feasible);
  EXPECT_NEAR((r.velocity_mps - Vec3(2, 1, 1)).norm(), 0.0, kTol);
}

TEST(OrcaLinearProgram, GivenPlaneProjectionOutsideBallThenOnCircleOfPlaneAndBall) {
  const Plane p = plane({0, 0, 1}, {0, 0, 1});  // v_z >= 1, ball 2: circle radius sqrt(3)
  const LpResult r = solve_velocity(std::span<const Plane>(&p, 1), 2.0, Vec3(5, 0, 0));
  EXPECT_TRUE(r.feasible);
  EXPECT_NEAR((r.velocity_mps - Vec3(std::sqrt(3.0), 0, 1)).norm(), 0.0, kTol);
}

TEST(OrcaLinearProgram, GivenTwoPlanesWhenBothViolatedThenOnTheirIntersectionLine) {
  const Plane planes[] = {plane({1, 0, 0}, {1, 0, 0}), plane({0, 1, 0}, {0, 1, 0})};
  const LpResult r = solve_velocity(planes, 10.0, Vec3(0, 0, 3));
  EXPECT_TRUE(r.feasible);
  EXPECT_NEAR((r.velocity_mps - Vec3(1, 1, 3)).norm(), 0.0, kTol);
}

TEST(OrcaLinearProgram, GivenThreePlanesWhenAllViolatedThenAtTheirVertex) {
  const Plane planes[] = {plane({1, 0, 0}, {1, 0, 0}), plane({0, 1, 0}, {0, 2, 0}), plane({0, 0, 1}, {0, 0, -1})};
  const LpResult r = solve_velocity(planes, 10.0, Vec3(0, 0, -5));
  EXPECT_TRUE(r.feasible);
  EXPECT_NEAR((r.velocity_mps - Vec3(1, 2, -1)).norm(), 0.0, kTol);
}

TEST(OrcaLinearProgram, GivenOpposingPlanesWhenInfeasibleThenMinimisesLargestViolation) {
  // v_x >= 1 and v_x <= -1: best is v_x = 0 with violation 1 for both.
  const Plane planes[] = {plane({1, 0, 0}, {1, 0, 0}), plane({-1, 0, 0}, {-1, 0, 0})};
  const LpResult r = solve_velocity(planes, 5.0, Vec3(0, 3, 0));
  EXPECT_FALSE(r.feasible);
  EXPECT_NEAR(r.velocity_mps.x(), 0.0, kTol);
}

TEST(OrcaLinearProgram, GivenPlaneBeyondSpeedBallWhenInfeasibleThenClosestPointOfBall) {
  const Plane p = plane({1, 0, 0}, {3, 0, 0});  // v_x >= 3 with max speed 2
  const LpResult r = solve_velocity(std::span<const Plane>(&p, 1), 2.0, Vec3(0, 1, 0));
  EXPECT_FALSE(r.feasible);
  EXPECT_NEAR((r.velocity_mps - Vec3(2, 0, 0)).norm(), 0.0, kTol);
}

// ---------------------------------------------------------------------------------------------
// Ellipsoids

// Certificate that offset d lies outside the Minkowski sum of ellipsoids a and b: the sum is
// contained in every ellipsoid Q_l = Qa/l + Qb/(1-l), l in (0,1), so d outside any of them is
// outside the sum (and the family's intersection is the sum itself).
bool certified_outside_sum(const Vec3& d, const Ellipsoid& a, const Ellipsoid& b) {
  for (int k = 1; k < 512; ++k) {
    const double l = k / 512.0;
    const double r2 = a.radius_xy_m * a.radius_xy_m / l + b.radius_xy_m * b.radius_xy_m / (1.0 - l);
    const double h2 = a.half_height_m * a.half_height_m / l + b.half_height_m * b.half_height_m / (1.0 - l);
    if ((d.x() * d.x() + d.y() * d.y()) / r2 + d.z() * d.z() / h2 > 1.0) return true;
  }
  return false;
}

TEST(OrcaEllipsoid, GivenEllipsoidPairsWhenSamplingAdmittedRelativeVelocitiesThenNoneCollidesWithinHorizon) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto rnd_vec = [&](double s) { return Vec3(s * (2 * u(rng) - 1), s * (2 * u(rng) - 1), s * (2 * u(rng) - 1)); };
  int checked = 0;
  int failures = 0;
  for (int situation = 0; situation < 40; ++situation) {
    AgentState self;
    self.shape = {0.3 + 0.7 * u(rng), 0.3 + 1.7 * u(rng)};
    self.time_horizon_s = 1.0 + 4.0 * u(rng);
    Neighbor nb;
    nb.shape = situation % 4 == 0 ? self.shape : Ellipsoid{0.3 + 0.7 * u(rng), 0.3 + 1.7 * u(rng)};
    const Ellipsoid bound = geometry::minkowski_bound(self.shape, nb.shape);
    do {
      nb.p_rel_m = rnd_vec(6.0);
    } while (geometry::normalized_distance(nb.p_rel_m, bound) < 1.2);
    const Vec3 v_ij = rnd_vec(4.0);
    nb.v_rel_mps = -v_ij;
    nb.responsibility = 1.0;  // the relative half-space itself
    const Constraint c = orca_constraint(self, nb, 0.1);
    ASSERT_TRUE(c.plane.normal.allFinite());
    // Relative velocities admitted by the half-space (self velocity 0, so v_i = v_ij + v_j and
    // the plane in v_ij is the same plane): sample strictly inside it.
    for (int s = 0; s < 60; ++s) {
      Vec3 x = rnd_vec(3.0);
      if (c.plane.normal.dot(x) < 0) x -= 2.0 * c.plane.normal.dot(x) * c.plane.normal;
      x += 1e-6 * c.plane.normal;
      const Vec3 v = v_ij + c.u_mps + x;  // v_i' = u + x, v_ij' = v_i' - v_j, v_j = -v_ij
      for (int k = 0; k <= 300; ++k) {
        const double t = self.time_horizon_s * k / 300.0;
        ++checked;
        if (!certified_outside_sum(nb.p_rel_m - t * v, self.shape, nb.shape)) ++failures;
      }
    }
  }
  EXPECT_EQ(failures, 0) << "of " << checked;
}

TEST(OrcaEllipsoid, GivenIdenticalEllipsoidsWhenBuiltThenCorrectedVelocityTouchesTrueObstacleExactly) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Ellipsoid drone{0.45, 0.9};
  const Ellipsoid sum{0.9, 1.8};  // exact Minkowski sum of two identical drones
  int tested = 0;
  for (int k = 0; k < 200; ++k) {
    AgentState self;
    self.shape = drone;
    self.time_horizon_s = 3.0;
    Neighbor nb;
    nb.shape = drone;
    nb.p_rel_m = Vec3(6 * u(rng), 6 * u(rng), 6 * u(rng));
    if (geometry::normalized_distance(nb.p_rel_m, sum) < 1.05) continue;
    const Vec3 v_ij(3 * u(rng), 3 * u(rng), 3 * u(rng));
    nb.v_rel_mps = -v_ij;
    const Constraint c = orca_constraint(self, nb, 0.1);
    ++tested;
    EXPECT_NEAR(min_normalized_distance(nb.p_rel_m, v_ij + c.u_mps, sum, self.time_horizon_s), 1.0, 1e-9)
        << "case " << k;
    // The half-space is exact: its boundary plane touches the obstacle, so a velocity slightly
    // past the plane towards the obstacle collides.
    EXPECT_LT(min_normalized_distance(nb.p_rel_m, v_ij + c.u_mps - 1e-3 * c.plane.normal, sum, self.time_horizon_s),
              1.0)
        << "case " << k;
  }
  EXPECT_GT(tested, 150);
}

TEST(OrcaEllipsoid, GivenVerticallyStackedDronesWhenBuiltThenHalfHeightIsRespected) {
  // Two drones 1.5 m apart vertically: spheres of radius 0.45 (sum 0.9) would not touch, the
  // ellipsoids (sum half-height 1.8) overlap: the colliding branch applies.
  AgentState self;
  self.shape = {0.45, 0.9};
  Neighbor nb;
  nb.shape = {0.45, 0.9};
  nb.p_rel_m = Vec3(0, 0, 1.5);
  const Constraint c = orca_constraint(self, nb, 0.1);
  EXPECT_EQ(c.branch, Branch::kColliding);
  EXPECT_LT(c.u_mps.z(), 0.0);  // push i down, away from j above
}

// ---------------------------------------------------------------------------------------------
// Non-cooperative neighbour: exponential convergence (paper, section III-B)

TEST(OrcaNonCooperative, GivenReciprocalAgentAndConstantVelocityOtherWhenSteppedThenCorrectionHalvesEveryStep) {
  const Solver solver(SolverParams{0.001, 1e-9});
  AgentState self = sphere_agent(1.0, 10.0, 5.0);
  self.velocity_mps = Vec3(1, 0.05, 0);
  self.preferred_velocity_mps = self.velocity_mps;  // the pilot keeps asking for it
  Vec3 p_i(0, 0, 0);
  Vec3 p_j(20, 0, 0);
  const Vec3 v_j(-1, 0, 0);  // never reacts
  std::vector<double> u_norm;
  for (int k = 0; k < 16; ++k) {
    Neighbor nb;
    nb.p_rel_m = p_j - p_i;
    nb.v_rel_mps = v_j - self.velocity_mps;
    nb.shape = {1.0, 1.0};
    nb.responsibility = 0.5;
    const Outcome out = solver.compute(self, std::span<const Neighbor>(&nb, 1));
    ASSERT_EQ(out.status, Status::kFeasible);
    ASSERT_TRUE(out.constraints[0].in_velocity_obstacle);
    u_norm.push_back(out.constraints[0].u_mps.norm());
    self.velocity_mps = out.new_velocity_mps;
    p_i += self.velocity_mps * 0.001;
    p_j += v_j * 0.001;
  }
  for (std::size_t k = 1; k < u_norm.size(); ++k) {
    EXPECT_NEAR(u_norm[k] / u_norm[k - 1], 0.5, 2e-3) << "step " << k;
  }
  EXPECT_LT(u_norm.back(), u_norm.front() * std::pow(0.5, 15) * 1.1);
}

TEST(OrcaNonCooperative, GivenFullResponsibilityWhenSteppedOnceThenCorrectionIsDoneInOneStep) {
  const Solver solver(SolverParams{0.001, 1e-9});
  AgentState self = sphere_agent(1.0, 10.0, 5.0);
  self.velocity_mps = Vec3(1, 0.05, 0);
  self.preferred_velocity_mps = self.velocity_mps;
  Neighbor nb;
  nb.p_rel_m = Vec3(20, 0, 0);
  nb.v_rel_mps = Vec3(-1, 0, 0) - self.velocity_mps;
  nb.shape = {1.0, 1.0};
  nb.responsibility = 1.0;
  const Outcome first = solver.compute(self, std::span<const Neighbor>(&nb, 1));
  self.velocity_mps = first.new_velocity_mps;
  nb.v_rel_mps = Vec3(-1, 0, 0) - self.velocity_mps;
  const Outcome second = solver.compute(self, std::span<const Neighbor>(&nb, 1));
  EXPECT_LT(second.constraints[0].u_mps.norm(), 1e-9 + 1e-6 * first.constraints[0].u_mps.norm());
}

// ---------------------------------------------------------------------------------------------
// Invariants over many seeded random situations

TEST(OrcaInvariants, GivenRandomSituationsWhenSolvedThenFiniteInSpeedBallFeasibleConstraintsMetAndOptimal) {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> pos(0.0, 1.0);
  auto vec = [&](double s) { return Vec3(s * u(rng), s * u(rng), s * u(rng)); };
  const Solver solver(SolverParams{0.1, 1e-9});
  int feasible = 0;
  int infeasible = 0;
  for (int k = 0; k < 1500; ++k) {
    AgentState self;
    self.shape = {0.3 + 0.7 * pos(rng), 0.3 + 1.2 * pos(rng)};
    self.max_speed_mps = 0.2 + 2.8 * pos(rng);
    self.time_horizon_s = 0.5 + 5.0 * pos(rng);
    self.velocity_mps = vec(self.max_speed_mps / std::sqrt(3.0));
    self.preferred_velocity_mps = vec(2.0 * self.max_speed_mps);
    std::vector<Neighbor> nbs(static_cast<std::size_t>(k % 11));
    for (Neighbor& nb : nbs) {
      nb.p_rel_m = vec(k % 3 == 0 ? 2.5 : 8.0);
      nb.v_rel_mps = vec(3.0);
      nb.shape = {0.3 + 0.7 * pos(rng), 0.3 + 1.2 * pos(rng)};
      nb.responsibility = k % 5 == 0 ? 1.0 : 0.5;
    }
    const Outcome out = solver.compute(self, nbs);
    ASSERT_NE(out.status, Status::kRefused) << out.refusal_reason;
    ASSERT_TRUE(out.new_velocity_mps.allFinite()) << "case " << k;
    ASSERT_EQ(out.constraints.size(), nbs.size());
    EXPECT_LE(out.new_velocity_mps.norm(), self.max_speed_mps * (1.0 + 1e-12) + 1e-12) << "case " << k;
    const double scale = 1e-9 * std::max(1.0, self.max_speed_mps);
    for (const Constraint& c : out.constraints) {
      ASSERT_TRUE(c.plane.normal.allFinite() && c.plane.point_mps.allFinite() && c.u_mps.allFinite());
      EXPECT_NEAR(c.plane.normal.norm(), 1.0, 1e-12);
      if (out.feasible) {
        EXPECT_LE(c.violation_mps, scale) << "case " << k;
      }
    }
    // Optimality, checked against random candidates in the speed ball.
    for (int s = 0; s < 50; ++s) {
      Vec3 cand = vec(self.max_speed_mps);
      if (cand.norm() > self.max_speed_mps) continue;
      double worst = 0.0;
      for (const Constraint& c : out.constraints) worst = std::max(worst, c.plane.normal.dot(c.plane.point_mps - cand));
      if (out.feasible) {
        if (worst <= 0.0) {  // a feasible candidate is never closer to the preferred velocity
          EXPECT_GE((cand - self.preferred_velocity_mps).norm(),
                    (out.new_velocity_mps - self.preferred_velocity_mps).norm() - scale)
              << "case " << k;
        }
      } else {
        EXPECT_GE(worst, out.largest_violation_mps - 1e-7) << "case " << k;  // minimal violation
      }
    }
    if (out.feasible) {
      ++feasible;
      EXPECT_EQ(out.status, Status::kFeasible);
      EXPECT_EQ(out.largest_violation_mps, 0.0);
    } else {
      ++infeasible;
      EXPECT_EQ(out.status, Status::kInfeasible);
      EXPECT_GT(out.largest_violation_mps, 0.0);
    }
  }
  EXPECT_GT(feasible, 300);
  EXPECT_GT(infeasible, 50);
}

// ---------------------------------------------------------------------------------------------
// Bad input

TEST(OrcaBadInput, GivenNonFiniteOrInvalidInputsWhenComputedThenRefusedWithReasonAndZeroVelocity) {
  const Solver solver;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* field;
    std::function<void(AgentState&, Neighbor&)> spoil;
  };
  const std::vector<Case> cases = {
      {"self.velocity_mps", [&](AgentState& a, Neighbor&) { a.velocity_mps.x() = nan; }},
      {"self.preferred_velocity_mps", [&](AgentState& a, Neighbor&) { a.preferred_velocity_mps.z() = inf; }},
      {"self.shape", [&](AgentState& a, Neighbor&) { a.shape.half_height_m = 0.0; }},
      {"self.max_speed_mps", [&](AgentState& a, Neighbor&) { a.max_speed_mps = -1.0; }},
      {"self.max_speed_mps", [&](AgentState& a, Neighbor&) { a.max_speed_mps = nan; }},
      {"self.time_horizon_s", [&](AgentState& a, Neighbor&) { a.time_horizon_s = 0.0; }},
      {"neighbors[0].p_rel_m", [&](AgentState&, Neighbor& n) { n.p_rel_m.y() = -inf; }},
      {"neighbors[0].v_rel_mps", [&](AgentState&, Neighbor& n) { n.v_rel_mps.y() = nan; }},
      {"neighbors[0].shape", [&](AgentState&, Neighbor& n) { n.shape.radius_xy_m = nan; }},
      {"neighbors[0].responsibility", [&](AgentState&, Neighbor& n) { n.responsibility = 0.0; }},
      {"neighbors[0].responsibility", [&](AgentState&, Neighbor& n) { n.responsibility = 1.5; }},
  };
  for (const Case& c : cases) {
    AgentState a = sphere_agent(1.0, 2.0);
    a.preferred_velocity_mps = Vec3(1, 0, 0);
    Neighbor n = neighbor_vij({10, 0, 0}, {2, 0, 0}, 1.0);
    c.spoil(a, n);
    const Outcome out = solver.compute(a, std::span<const Neighbor>(&n, 1));
    EXPECT_EQ(out.status, Status::kRefused) << c.field;
    EXPECT_FALSE(out.feasible);
    EXPECT_EQ(out.new_velocity_mps, Vec3::Zero()) << c.field;
    EXPECT_TRUE(out.constraints.empty());
    EXPECT_EQ(out.refusal_reason.rfind(c.field, 0), 0u) << out.refusal_reason;
  }
}

TEST(OrcaBadInput, GivenInvalidSolverParamsWhenConstructedThenThrowsNamingField) {
  try {
    Solver s(SolverParams{0.0, 1e-9});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("time_step_s"), std::string::npos);
  }
  EXPECT_THROW(Solver(SolverParams{std::numeric_limits<double>::quiet_NaN(), 1e-9}), std::invalid_argument);
  EXPECT_THROW(Solver(SolverParams{0.1, -1.0}), std::invalid_argument);
}

TEST(OrcaBadInput, GivenZeroMaxSpeedWhenComputedThenZeroVelocityNotRefused) {
  const Solver solver;
  AgentState a = sphere_agent(1.0, 2.0, 0.0);
  a.preferred_velocity_mps = Vec3(1, 0, 0);
  const Outcome out = solver.compute(a, {});
  EXPECT_EQ(out.status, Status::kFeasible);
  EXPECT_EQ(out.new_velocity_mps.norm(), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Sphere scenario (small): everybody arrives, nobody overlaps

TEST(OrcaSphere, GivenSmallSphereScenarioWhenRunThenAllArriveWithAtMostSlightOverlap) {
  SphereScenario sc;
  sc.agents = 60;
  std::vector<Vec3> goals;
  Simulation sim = sc.make(goals);
  double min_sep = std::numeric_limits<double>::infinity();
  int steps = 0;
  while (!SphereScenario::all_arrived(sim, goals) && steps < 3000) {
    SphereScenario::set_preferred(sim, goals);
    min_sep = std::min(min_sep, sim.step());
    ++steps;
  }
  EXPECT_LT(steps, 3000);
  // The crowded centre makes some programs infeasible (then the largest violation is
  // minimised, and a slight overlap is possible, as in RVO2-3D); it must stay slight.
  EXPECT_GE(min_sep, 0.95 * 2.0 * SphereScenario::kRadius);
}


// ---------------------------------------------------------------------------------------------
// Holding the vertical velocity (issue 15: avoid in the plane, climb or descend only if needed)

// Drones of the project's ORCA shape, a neighbour 2 m ahead and 0.3 m above, closing head-on at
// 1.4 m/s: the 3-D optimum of the tall ellipsoid's half-space dives (the normal has a vertical
// part), which is what loses the neighbour's tags from a sideways camera.
AgentState drone_agent() {
  AgentState a;
  a.shape = {0.45, 0.9};
  a.max_speed_mps = 2.0;
  a.time_horizon_s = 3.0;
  a.velocity_mps = Vec3(0.7, 0, 0);
  a.preferred_velocity_mps = Vec3(0.7, 0, 0);
  return a;
}

Neighbor drone_ahead_above() {
  Neighbor n;
  n.p_rel_m = Vec3(2.0, 0.1, 0.3);
  n.v_rel_mps = Vec3(-1.4, 0, 0);
  n.shape = {0.45, 0.9};
  return n;
}

TEST(OrcaHoldVertical, GivenADroneAheadAndAboveWhenHoldingVerticalVelocityThenTheAnswerKeepsVzAndMeetsEveryHalfSpace) {
  const Solver solver(SolverParams{1.0 / 30.0, 1e-9});
  AgentState self = drone_agent();
  const std::vector<Neighbor> nbs{drone_ahead_above()};
  const Outcome plain = solver.compute(self, nbs);
  ASSERT_EQ(plain.status, Status::kFeasible);
  EXPECT_FALSE(plain.vertical_held);
  EXPECT_LT(plain.new_velocity_mps.z(), -0.05) << "the paper's 3-D ORCA dives under the neighbour";

  self.hold_vertical_velocity = true;
  const Outcome held = solver.compute(self, nbs);
  ASSERT_EQ(held.status, Status::kFeasible);
  EXPECT_TRUE(held.vertical_held);
  EXPECT_NEAR(held.new_velocity_mps.z(), 0.0, 1e-9);
  // A point of the same ORCA set: every half-space met, inside the speed ball.
  for (const Constraint& c : held.constraints) EXPECT_LE(c.violation_mps, 1e-9);
  EXPECT_LE(held.new_velocity_mps.norm(), self.max_speed_mps + 1e-12);
  // The same half-spaces as plain ORCA's, and no closer to v_pref than its optimum.
  EXPECT_NEAR((held.constraints[0].plane.normal - plain.constraints[0].plane.normal).norm(), 0.0, 1e-12);
  EXPECT_GE((held.new_velocity_mps - self.preferred_velocity_mps).norm(),
            (plain.new_velocity_mps - self.preferred_velocity_mps).norm() - 1e-12);
  EXPECT_GT(std::abs(held.new_velocity_mps.y()), 0.05) << "it passes sideways instead";
}

// An agent descending at its full speed (1.5 m/s), and a drone straight below it.
AgentState descending_at_full_speed() {
  AgentState a = drone_agent();
  a.max_speed_mps = 1.5;
  a.velocity_mps = Vec3(0, 0, -1.5);
  a.preferred_velocity_mps = Vec3(0, 0, -1.5);
  return a;
}

Neighbor drone_straight_below() {
  Neighbor n;
  n.p_rel_m = Vec3(0.0, 0.0, -2.5);
  n.v_rel_mps = Vec3(0, 0, 1.5);
  n.shape = {0.45, 0.9};
  return n;
}

TEST(OrcaHoldVertical, GivenNoVelocityInThePlaneMeetsTheHalfSpacesWhenHoldingThenTheAnswerIsPlainOrcas) {
  // A neighbour straight below while the agent descends at its full speed: in the plane
  // v_z = -1.5 m/s the speed ball leaves the one point (0, 0, -1.5), inside the velocity
  // obstacle, so the slice is empty and the full 3-D program decides (it brakes the descent).
  const Solver solver(SolverParams{1.0 / 30.0, 1e-9});
  AgentState self = descending_at_full_speed();
  const Neighbor below = drone_straight_below();
  const std::vector<Neighbor> nbs{below};
  const Outcome plain = solver.compute(self, nbs);
  self.hold_vertical_velocity = true;
  const Outcome held = solver.compute(self, nbs);
  EXPECT_FALSE(held.vertical_held);
  EXPECT_EQ(held.status, plain.status);
  EXPECT_EQ(held.new_velocity_mps, plain.new_velocity_mps);
  EXPECT_GT(held.new_velocity_mps.z(), -1.5 + 0.1) << "it has to brake its descent";
}

TEST(OrcaHoldVertical, GivenNoNeighboursWhenHoldingThenThePreferredVelocityIsTakenAsIs) {
  const Solver solver;
  AgentState self = drone_agent();
  self.preferred_velocity_mps = Vec3(0.5, 0.0, 0.3);
  self.hold_vertical_velocity = true;
  const Outcome out = solver.compute(self, {});
  EXPECT_EQ(out.new_velocity_mps, self.preferred_velocity_mps);
}

TEST(OrcaHoldVertical, GivenAnEmptySliceWhenHoldingAlwaysThenThePilotsVerticalVelocityIsKept) {
  // The neighbour straight below while descending at full speed (the test above): the 3-D
  // program brakes the descent; in the plane always nothing of the slice but (0, 0, -1.5) is
  // left, and that is the answer (the cost the header names: only sideways avoidance remains).
  const Solver solver(SolverParams{1.0 / 30.0, 1e-9});
  AgentState self = descending_at_full_speed();
  const Neighbor below = drone_straight_below();
  self.hold_vertical_velocity = true;
  self.hold_vertical_always = true;
  const Outcome out = solver.compute(self, {&below, 1});
  EXPECT_TRUE(out.vertical_held);
  EXPECT_EQ(out.status, Status::kInfeasible);
  EXPECT_FALSE(out.feasible);
  EXPECT_NEAR((out.new_velocity_mps - Vec3(0, 0, -1.5)).norm(), 0.0, 1e-12);
  EXPECT_GT(out.largest_violation_mps, 0.0);
  self.hold_vertical_always = false;
  EXPECT_FALSE(solver.compute(self, {&below, 1}).vertical_held) << "without it the 3-D program decides";
}

// The largest in-plane violation of v over the constraints' half-spaces restricted to the slice
// v_z = v.z (each normalised by |n_xy|), the quantity the slice's answer minimises.
double in_plane_violation(const Outcome& out, const Vec3& v) {
  double worst = -1e300;
  for (const Constraint& c : out.constraints) {
    const Vec3& n = c.plane.normal;
    const double len = std::hypot(n.x(), n.y());
    if (len < 1e-9) continue;
    worst = std::max(worst, n.dot(c.plane.point_mps - v) / len);
  }
  return worst;
}

TEST(OrcaHoldVertical, GivenACrowdClosingInThePlaneWhenHoldingAlwaysThenTheAnswerIsTheSlicesLeastViolation) {
  // Three drones closing from 120 degrees apart: no velocity of the plane meets all three
  // half-spaces, the 3-D program climbs or descends; in the plane always the answer stays in the
  // plane and no point of the slice's disc violates less (a 201 x 201 grid of it).
  const Solver solver(SolverParams{1.0 / 30.0, 1e-9});
  AgentState self = drone_agent();
  self.velocity_mps = Vec3(0.3, 0.0, 0.0);
  self.preferred_velocity_mps = Vec3(0.7, 0.0, 0.1);
  std::vector<Neighbor> nbs;
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * M_PI * k / 3.0 + 0.2;
    Neighbor n;
    n.p_rel_m = Vec3(1.3 * std::cos(a), 1.3 * std::sin(a), 0.05 * k);
    n.v_rel_mps = -1.2 * Vec3(std::cos(a), std::sin(a), 0.0);
    n.shape = {0.45, 0.9};
    nbs.push_back(n);
  }
  self.hold_vertical_velocity = true;
  const Outcome when_possible = solver.compute(self, nbs);
  ASSERT_FALSE(when_possible.vertical_held) << "the slice must be empty for this test";
  EXPECT_GT(std::abs(when_possible.new_velocity_mps.z() - 0.1), 0.05) << "the 3-D program leaves the plane";
  self.hold_vertical_always = true;
  const Outcome out = solver.compute(self, nbs);
  ASSERT_TRUE(out.vertical_held);
  EXPECT_FALSE(out.feasible);
  EXPECT_NEAR(out.new_velocity_mps.z(), 0.1, 1e-12);
  EXPECT_LE(out.new_velocity_mps.norm(), self.max_speed_mps + 1e-9);
  const double best = in_plane_violation(out, out.new_velocity_mps);
  EXPECT_GT(best, 0.0);
  const double r_xy = std::sqrt(self.max_speed_mps * self.max_speed_mps - 0.01);
  for (int i = 0; i <= 200; ++i) {
    for (int j = 0; j <= 200; ++j) {
      const Vec3 v(r_xy * (i / 100.0 - 1.0), r_xy * (j / 100.0 - 1.0), 0.1);
      if (std::hypot(v.x(), v.y()) > r_xy) continue;
      ASSERT_GE(in_plane_violation(out, v), best - 1e-9) << "grid point " << v.transpose() << " violates less";
    }
  }
  // The half-spaces are plain ORCA's.
  for (std::size_t k = 0; k < nbs.size(); ++k) {
    EXPECT_NEAR((out.constraints[k].plane.normal - when_possible.constraints[k].plane.normal).norm(), 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace orcamesh::orca
