// Optimality of the velocity programs as a tested property: over thousands of seeded programs
// the solver's answer equals an independent exact solution (test/exact_lp.hpp, active-set
// enumeration) within 1e-6 m/s, for the 3-D program (closest feasible velocity) and for the
// infeasible fallback (smallest largest violation in the speed ball).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "exact_lp.hpp"
#include "orcamesh/orca/orca.hpp"

namespace orcamesh::orca {
namespace {

constexpr double kOptimumTol = 1e-6;  // m/s, against the exact solution

// Programs drawn per test. Release: about 0.4 s and 0.8 s; under ASan+UBSan about 1.3 s and 3.6 s.
constexpr int kFeasibleDraws = 8000;    // about 7700 of them feasible
constexpr int kInfeasibleDraws = 3000;  // about 2400 of them infeasible by a margin

std::vector<exact::HalfSpace> half_spaces(const std::vector<Plane>& planes) {
  std::vector<exact::HalfSpace> hs;
  for (const Plane& p : planes) hs.push_back({p.normal, p.normal.dot(p.point_mps)});
  return hs;
}

double largest_violation(const std::vector<exact::HalfSpace>& hs, const Vec3& v) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const exact::HalfSpace& h : hs) worst = std::max(worst, h.b - h.n.dot(v));
  return worst;
}

// One seeded program: the planes and the preferred velocity, with what kind of case it is.
struct Program {
  std::vector<Plane> planes;
  double max_speed_mps = 1.0;
  Vec3 preferred_mps = Vec3::Zero();
  bool static_neighbors = false;
  bool many = false;
};

enum class Preferred { kZero, kNearZero, kInside, kBeyondBall };

class Generator {
 public:
  explicit Generator(unsigned seed) : rng_(seed) {}

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  Vec3 direction() {
    Vec3 v;
    do {
      v = Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    } while (v.squaredNorm() > 1.0 || v.squaredNorm() < 1e-6);
    return v.normalized();
  }
  Vec3 in_ball(double r) { return std::cbrt(uniform(0, 1)) * r * direction(); }

  Vec3 preferred(Preferred kind, double r) {
    switch (kind) {
      case Preferred::kZero:
        return Vec3::Zero();
      case Preferred::kNearZero:  // a hovering drone: 0.1 % to 3 % of the speed limit
        return uniform(1e-3, 3e-2) * r * direction();
      case Preferred::kInside:
        return in_ball(r);
      case Preferred::kBeyondBall:
        return uniform(1.05, 4.0) * r * direction();
    }
    return Vec3::Zero();
  }

  // ORCA planes of a neighbourhood, built by the solver's own constraint code (the programs
  // are what is under test; where the planes come from only has to be realistic).
  Program orca_scene(Preferred pref, bool static_neighbors, int n, bool crowded) {
    Program prog;
    AgentState self;
    const double radius = uniform(0.2, 1.0);
    self.shape = {radius, radius};
    self.max_speed_mps = uniform(0.2, 3.0);
    self.time_horizon_s = uniform(0.5, 10.0);
    self.velocity_mps = in_ball(self.max_speed_mps);
    self.preferred_velocity_mps = preferred(pref, self.max_speed_mps);
    const double dt = uniform(0.05, 0.2);
    for (int j = 0; j < n; ++j) {
      Neighbor nb;
      const double rj = uniform(0.2, 2.0);
      nb.shape = {rj, rj};
      const double reach = radius + rj;
      // Crowded: some already overlap (the colliding branch), the others close by.
      const double dist = crowded ? uniform(0.6, 2.0) * reach : uniform(1.05 * reach, reach + 12.0);
      nb.p_rel_m = dist * direction();
      const Vec3 v_j = static_neighbors ? Vec3::Zero() : in_ball(self.max_speed_mps);
      nb.v_rel_mps = v_j - self.velocity_mps;
      nb.responsibility = integer(0, 4) == 0 ? 1.0 : 0.5;
      prog.planes.push_back(orca_constraint(self, nb, dt).plane);
    }
    prog.max_speed_mps = self.max_speed_mps;
    prog.preferred_mps = self.preferred_velocity_mps;
    prog.static_neighbors = static_neighbors;
    prog.many = n > 10;
    return prog;
  }

  // Random planes, offsets b uniform in [b_lo, b_hi]·r, or with `concurrent` all through one
  // point in the ball (the degenerate vertex of issue 13); one in ten is copied twice
  // (duplicate neighbours).
  Program raw_planes(Preferred pref, int n, double b_lo, double b_hi, bool concurrent) {
    Program prog;
    prog.max_speed_mps = uniform(0.2, 3.0);
    const double r = prog.max_speed_mps;
    prog.preferred_mps = preferred(pref, r);
    const Vec3 q = in_ball(0.9 * r);
    for (int j = 0; j < n; ++j) {
      const Vec3 normal = direction();
      const double b = concurrent ? normal.dot(q) : uniform(b_lo, b_hi) * r;
      prog.planes.push_back(Plane{b * normal, normal});
      if (integer(0, 9) == 0) prog.planes.push_back(prog.planes.back());
    }
    prog.many = prog.planes.size() > 10;
    return prog;
  }

 private:
  std::mt19937 rng_;
};

struct Tally {
  int cases = 0;
  int zero = 0;
  int near_zero = 0;
  int beyond = 0;
  int static_neighbors = 0;
  int many = 0;
  double max_error = 0.0;
};

TEST(OrcaLpOptimality, GivenSeededFeasibleProgramsWhenSolvedThenVelocityIsTheExactProjectionWithin1e6) {
  Generator gen(1313);
  Tally t;
  int skipped_infeasible = 0;
  for (int k = 0; k < kFeasibleDraws; ++k) {
    const auto pref = static_cast<Preferred>(k % 4);
    const bool many = k % 7 == 0;
    const int n = many ? gen.integer(11, 24) : gen.integer(1, 10);
    Program prog;
    switch (k % 5) {
      case 0:
      case 1:
        prog = gen.orca_scene(pref, /*static_neighbors=*/true, n, false);
        break;
      case 2:
        prog = gen.orca_scene(pref, false, n, false);
        break;
      case 3:
        prog = gen.raw_planes(pref, n, -1.0, 0.3, false);
        break;
      default:
        prog = gen.raw_planes(pref, n, 0.0, 0.0, /*concurrent=*/true);
        break;
    }
    const auto hs = half_spaces(prog.planes);
    const auto exact = exact::exact_projection(hs, prog.max_speed_mps, prog.preferred_mps);
    if (!exact) {
      ++skipped_infeasible;
      continue;
    }
    const LpResult got = solve_velocity(prog.planes, prog.max_speed_mps, prog.preferred_mps);
    ++t.cases;
    t.zero += pref == Preferred::kZero;
    t.near_zero += pref == Preferred::kNearZero;
    t.beyond += pref == Preferred::kBeyondBall;
    t.static_neighbors += prog.static_neighbors;
    t.many += prog.many;
    EXPECT_TRUE(got.feasible) << "case " << k;
    const double error = (got.velocity_mps - *exact).norm();
    t.max_error = std::max(t.max_error, error);
    EXPECT_LE(error, kOptimumTol) << "case " << k << ": |v_pref| " << prog.preferred_mps.norm() << ", "
                                  << prog.planes.size() << " planes";
    EXPECT_LE(got.velocity_mps.norm(), prog.max_speed_mps * (1.0 + 1e-12)) << "case " << k;
  }
  // Every kind of case is there, thousands in all.
  EXPECT_GE(t.cases, 7000);
  EXPECT_GE(t.zero, 1800);
  EXPECT_GE(t.near_zero, 1800);
  EXPECT_GE(t.beyond, 1800);
  EXPECT_GE(t.static_neighbors, 3000);
  EXPECT_GE(t.many, 1000);
  RecordProperty("feasible_cases", t.cases);
  std::printf("feasible programs: %d (zero pref %d, near-zero %d, beyond ball %d, static %d, many %d), "
              "%d infeasible skipped; largest error %.3g m/s\n",
              t.cases, t.zero, t.near_zero, t.beyond, t.static_neighbors, t.many, skipped_infeasible, t.max_error);
}

TEST(OrcaLpOptimality, GivenSeededInfeasibleProgramsWhenSolvedThenLargestViolationIsTheExactMinimaxWithin1e6) {
  Generator gen(1414);
  Tally t;
  int skipped_feasible = 0;
  for (int k = 0; k < kInfeasibleDraws; ++k) {
    const auto pref = static_cast<Preferred>(k % 4);
    const bool many = k % 7 == 0;
    const int n = many ? gen.integer(11, 16) : gen.integer(2, 10);
    Program prog;
    switch (k % 3) {
      case 0:
        prog = gen.orca_scene(pref, /*static_neighbors=*/true, n, /*crowded=*/true);
        break;
      case 1:
        prog = gen.orca_scene(pref, false, n, true);
        break;
      default:
        prog = gen.raw_planes(pref, n, -0.2, 1.2, false);
        break;
    }
    const auto hs = half_spaces(prog.planes);
    // Infeasible by a margin: the set is still empty with every half-space widened by 1e-7.
    if (exact::exact_projection(hs, prog.max_speed_mps, Vec3::Zero(), 1e-7, 1e-12, true)) {
      ++skipped_feasible;
      continue;
    }
    const double minimax = exact::exact_min_largest_violation(hs, prog.max_speed_mps);
    const LpResult got = solve_velocity(prog.planes, prog.max_speed_mps, prog.preferred_mps);
    ++t.cases;
    t.static_neighbors += prog.static_neighbors;
    t.many += prog.many;
    EXPECT_FALSE(got.feasible) << "case " << k;
    EXPECT_LE(got.velocity_mps.norm(), prog.max_speed_mps * (1.0 + 1e-12)) << "case " << k;
    const double error = std::abs(largest_violation(hs, got.velocity_mps) - minimax);
    t.max_error = std::max(t.max_error, error);
    EXPECT_LE(error, kOptimumTol) << "case " << k << ": minimax " << minimax << ", " << prog.planes.size()
                                  << " planes";
  }
  EXPECT_GE(t.cases, 2000);
  EXPECT_GE(t.static_neighbors, 700);
  EXPECT_GE(t.many, 400);
  RecordProperty("infeasible_cases", t.cases);
  std::printf("infeasible programs: %d (static %d, many %d), %d feasible skipped; largest error %.3g m/s\n", t.cases,
              t.static_neighbors, t.many, skipped_feasible, t.max_error);
}

// The Solver as a whole (constraints, then the programs) on the hovering case of issue 13,
// rebuilt from its neighbours: the answer is the exact optimum, v_i / 2, where all seven
// cone-branch planes of the static neighbours meet.
TEST(OrcaLpOptimality, GivenHoveringAgentAmongStaticNeighboursWhenComputedThenFeasibleAtTheExactOptimum) {
  AgentState self;
  self.velocity_mps = Vec3(0.812196136, 0.500831306, 0.0878354087);
  self.preferred_velocity_mps = Vec3(-0.0155968601, -0.00363607309, -0.00692519359);
  self.shape = {0.699850261, 0.699850261};
  self.max_speed_mps = 1.19564009;
  self.time_horizon_s = 8.5385437;
  const Vec3 p_self(5.54282188, 7.76266623, -4.77655125);
  const double neighbours[9][4] = {
      {5.70547676, 12.8108482, -4.234447, 1.66396737},   {8.5512085, 6.64109468, -6.3260994, 1.67076421},
      {6.80957031, 7.77063847, -5.26850653, 0.236381188}, {5.5977354, 8.85330868, 1.12644434, 1.90836072},
      {4.40991879, 3.88445282, -2.09400749, 0.81125778},  {3.70192862, 9.7775383, -5.85890245, 1.01242483},
      {6.91191721, 7.61598063, -3.50730658, 0.947246969}, {10.4538498, 6.25012112, -2.23153019, 1.07704091},
      {9.63952637, 8.07541561, -2.94445992, 0.361743212}};
  std::vector<Neighbor> nbs;
  for (const auto& row : neighbours) {
    Neighbor nb;
    nb.p_rel_m = Vec3(row[0], row[1], row[2]) - p_self;
    nb.v_rel_mps = -self.velocity_mps;  // static neighbour
    nb.shape = {row[3], row[3]};
    nbs.push_back(nb);
  }
  const Outcome out = Solver(SolverParams{0.125, 1e-9}).compute(self, nbs);
  ASSERT_EQ(out.status, Status::kFeasible);
  std::vector<Plane> planes;
  for (const Constraint& c : out.constraints) planes.push_back(c.plane);
  const auto exact = exact::exact_projection(half_spaces(planes), self.max_speed_mps, self.preferred_velocity_mps);
  ASSERT_TRUE(exact.has_value());
  EXPECT_LE((out.new_velocity_mps - *exact).norm(), kOptimumTol);
  EXPECT_LE((out.new_velocity_mps - 0.5 * self.velocity_mps).norm(), kOptimumTol);
  EXPECT_EQ(out.largest_violation_mps, 0.0);
}

}  // namespace
}  // namespace orcamesh::orca
