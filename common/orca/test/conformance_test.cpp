// Conformance with the public reference RVO2-3D (test/data, README there): 400 seeded random
// cases, plus the hovering case of issue 13 and 37 near-parallel cone-branch cases. Every case
// is also compared with the exact optimum: the exact solution (test/exact_lp.hpp) over ORCA
// planes built here, independently of src/orca.cpp, from the paper's geometry in double
// precision. Where RVO2-3D's single precision is not accurate (near-parallel p_rel and v_ij in
// the cone branch) only the exact optimum is the reference.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "exact_lp.hpp"
#include "orcamesh/orca/conformance.hpp"

namespace orcamesh::orca {
namespace {

constexpr double kExactTol = 1e-6;  // m/s, against the exact optimum
// A case's reference is trusted when every cone-branch neighbour has rho <= this (see
// single_precision_rho); in the data the reference is then within 1.3e-5 m/s of the optimum.
constexpr double kRhoTrusted = 1e-4;

std::vector<ConformanceCase> load(const std::string& file) {
  std::ifstream in(std::string(ORCA_TEST_DATA_DIR) + "/" + file);
  EXPECT_TRUE(in.good()) << file;
  return read_conformance_csv(in);
}
std::vector<ConformanceCase> random_cases() { return load("rvo2_3d_cases.csv"); }
std::vector<ConformanceCase> all_cases() {
  std::vector<ConformanceCase> cases = random_cases();
  for (ConformanceCase& c : load("rvo2_3d_extra_cases.csv")) cases.push_back(std::move(c));
  return cases;
}

double col(const ConformanceCase& c, const std::string& name) { return std::stod(c.columns.at(name)); }
Vec3 ref_velocity(const ConformanceCase& c) {
  return Vec3(col(c, "ref_new_vx"), col(c, "ref_new_vy"), col(c, "ref_new_vz"));
}

// RVO2-3D's cone branch finds the tangent ball's centre t·p_rel from the discriminant
// (p·v)² − |p|² c = |p × v|² R² / (|p|² − R²), a difference of two numbers of size |p|²|v|².
// In single precision (eps 6e-8) its relative error is about
//   rho = 6e-8 (|p|² − R²) / (R² sin²θ),  θ the angle between p_rel and v_ij,
// and the plane is poorly determined once rho is not small.
double single_precision_rho(const Vec3& p, const Vec3& v, double R) {
  const double sin_sq = p.normalized().cross(v).squaredNorm() / std::max(v.squaredNorm(), 1e-300);
  return 6e-8 * (p.squaredNorm() - R * R) / (R * R * std::max(sin_sq, 1e-300));
}

// The case's ORCA half-spaces, built independently: the neighbours nearer than neighbor_dist
// (at most max_neighbors, nearest first, as in RVO2-3D), each taking half the avoidance.
struct IndependentPlanes {
  std::vector<exact::HalfSpace> hs;
  double worst_rho = 0.0;  // largest single_precision_rho over cone-branch neighbours
};

IndependentPlanes independent_planes(const ConformanceCase& c) {
  const SimAgent& a = c.agent;
  std::vector<const SimAgent*> near;
  for (const SimAgent& o : c.others) {
    if ((o.position_m - a.position_m).squaredNorm() < a.neighbor_dist_m * a.neighbor_dist_m) near.push_back(&o);
  }
  std::sort(near.begin(), near.end(), [&](const SimAgent* x, const SimAgent* y) {
    return (x->position_m - a.position_m).squaredNorm() < (y->position_m - a.position_m).squaredNorm();
  });
  if (near.size() > a.max_neighbors) near.resize(a.max_neighbors);
  IndependentPlanes out;
  const double tau = a.time_horizon_s;
  const double dt = c.params.time_step_s;
  for (const SimAgent* o : near) {
    const Vec3 p = o->position_m - a.position_m;
    const Vec3 v = a.velocity_mps - o->velocity_mps;  // v_ij
    const double R = a.shape.radius_xy_m + o->shape.radius_xy_m;
    Vec3 n;
    Vec3 u;
    if (p.squaredNorm() > R * R) {
      const Vec3 w = v - p / tau;
      const double wp = w.dot(p);
      if (wp < 0.0 && wp * wp > R * R * w.squaredNorm()) {
        // Cut-off cap: straight out from the sphere of centre p/tau, radius R/tau.
        n = w.normalized();
        u = (R / tau - w.norm()) * n;
      } else {
        // Cone side, in tangent-ball form: the ball of radius R t about t p is inscribed in the
        // cone; t is the one for which v − t p is the cone's normal where that ball touches it,
        // t = (p·v + sqrt((p·v)² − |p|² c)) / |p|², c = |v|² − |p × v|² / (|p|² − R²).
        const double a2 = p.squaredNorm();
        const double b = p.dot(v);
        const double cc = v.squaredNorm() - p.cross(v).squaredNorm() / (a2 - R * R);
        const double t = (b + std::sqrt(std::max(0.0, b * b - a2 * cc))) / a2;
        const Vec3 ww = v - t * p;
        n = ww.normalized();
        u = (R * t - ww.norm()) * n;
        out.worst_rho = std::max(out.worst_rho, single_precision_rho(p, v, R));
      }
    } else {
      // Overlapping: leave within one step (the cut-off sphere of horizon dt).
      const Vec3 w = v - p / dt;
      n = w.normalized();
      u = (R / dt - w.norm()) * n;
    }
    out.hs.push_back({n, n.dot(a.velocity_mps + 0.5 * u)});
  }
  return out;
}

TEST(OrcaConformance, GivenReferenceCasesWhenFeasibleAndAccurateInSinglePrecisionThenVelocityMatchesRvo2Within1e4TimesMaxSpeed) {
  const auto cases = all_cases();
  ASSERT_EQ(cases.size(), 438u);
  int feasible = 0;
  for (const ConformanceCase& c : cases) {
    if (col(c, "ref_feasible") != 1.0) continue;
    if (independent_planes(c).worst_rho > kRhoTrusted) continue;  // checked against the exact optimum only
    ++feasible;
    const Outcome out = run_conformance_case(c);
    ASSERT_NE(out.status, Status::kRefused) << c.case_id << ": " << out.refusal_reason;
    EXPECT_EQ(out.constraints.size(), static_cast<std::size_t>(col(c, "ref_n_planes"))) << "case " << c.case_id;
    EXPECT_TRUE(out.feasible) << "case " << c.case_id;
    const double tol = 1e-4 * std::max(1.0, c.agent.max_speed_mps);
    EXPECT_LE((out.new_velocity_mps - ref_velocity(c)).norm(), tol) << "case " << c.case_id;
  }
  EXPECT_GE(feasible, 200);  // the data set must exercise both outcomes
}

TEST(OrcaConformance, GivenReferenceCasesWhenInfeasibleAndAccurateInSinglePrecisionThenLargestViolationMatchesRvo2Within1e4) {
  const auto cases = all_cases();
  int infeasible = 0;
  for (const ConformanceCase& c : cases) {
    if (col(c, "ref_feasible") != 0.0) continue;
    if (independent_planes(c).worst_rho > kRhoTrusted) continue;
    ++infeasible;
    const Outcome out = run_conformance_case(c);
    ASSERT_NE(out.status, Status::kRefused) << c.case_id << ": " << out.refusal_reason;
    EXPECT_FALSE(out.feasible) << "case " << c.case_id;
    EXPECT_NEAR(out.largest_violation_mps, col(c, "ref_max_violation"), 1e-4) << "case " << c.case_id;
    EXPECT_LE(out.new_velocity_mps.norm(), c.agent.max_speed_mps * (1.0 + 1e-12)) << "case " << c.case_id;
  }
  EXPECT_GE(infeasible, 100);
}

TEST(OrcaConformance, GivenEveryReferenceCaseWhenSolvedThenResultIsTheExactOptimumOverIndependentlyBuiltPlanesWithin1e6) {
  const auto cases = all_cases();
  int feasible = 0;
  int infeasible = 0;
  double worst_error = 0.0;
  for (const ConformanceCase& c : cases) {
    const IndependentPlanes planes = independent_planes(c);
    const Outcome out = run_conformance_case(c);
    ASSERT_NE(out.status, Status::kRefused) << c.case_id << ": " << out.refusal_reason;
    ASSERT_EQ(out.constraints.size(), planes.hs.size()) << "case " << c.case_id;
    const double r = c.agent.max_speed_mps;
    const auto exact = exact::exact_projection(planes.hs, r, c.agent.preferred_velocity_mps);
    double error = 0.0;
    if (exact) {
      ++feasible;
      EXPECT_TRUE(out.feasible) << "case " << c.case_id;
      error = (out.new_velocity_mps - *exact).norm();
    } else {
      ++infeasible;
      EXPECT_FALSE(out.feasible) << "case " << c.case_id;
      error = std::abs(out.largest_violation_mps - exact::exact_min_largest_violation(planes.hs, r));
    }
    worst_error = std::max(worst_error, error);
    EXPECT_LE(error, kExactTol) << "case " << c.case_id;
  }
  EXPECT_GE(feasible, 250);
  EXPECT_GE(infeasible, 150);
  std::printf("%d feasible, %d infeasible cases; largest error against the exact optimum %.3g m/s\n", feasible,
              infeasible, worst_error);
}

TEST(OrcaConformance, GivenNearParallelConeCasesWhereRvo2SinglePrecisionIsInaccurateWhenSolvedThenTheExactOptimumIsKept) {
  int sensitive = 0;
  int reference_off = 0;  // the reference is further than its usual tolerance from the optimum
  double reference_worst = 0.0;
  for (const ConformanceCase& c : all_cases()) {
    const IndependentPlanes planes = independent_planes(c);
    if (planes.worst_rho <= kRhoTrusted || col(c, "ref_feasible") != 1.0) continue;
    ++sensitive;
    const auto exact = exact::exact_projection(planes.hs, c.agent.max_speed_mps, c.agent.preferred_velocity_mps);
    ASSERT_TRUE(exact.has_value()) << "case " << c.case_id;
    const Outcome out = run_conformance_case(c);
    EXPECT_TRUE(out.feasible) << "case " << c.case_id;
    EXPECT_LE((out.new_velocity_mps - *exact).norm(), kExactTol) << "case " << c.case_id;
    const double ref_error = (ref_velocity(c) - *exact).norm();
    reference_worst = std::max(reference_worst, ref_error);
    reference_off += ref_error > 1e-4 * std::max(1.0, c.agent.max_speed_mps);
  }
  EXPECT_GE(sensitive, 30);
  EXPECT_GE(reference_off, 10);  // these cases would fail against the reference: it is not the oracle
  std::printf("%d single-precision-sensitive cases; RVO2-3D is off the optimum by more than 1e-4 in %d, by up "
              "to %.3g m/s\n",
              sensitive, reference_off, reference_worst);
}

// Issue 13: a drone hovering (preferred velocity 0.017 m/s) among nine static neighbours. All
// seven cone planes pass through v_i / 2, the optimum; the solver once read the round-off
// there as infeasibility and answered 1.21 m/s from the preferred velocity instead of 0.49.
TEST(OrcaConformance, GivenHoveringDroneAmongNineStaticNeighboursWhenSolvedThenFeasibleAndMatchesRvo2) {
  const auto cases = load("rvo2_3d_extra_cases.csv");
  const auto it = std::find_if(cases.begin(), cases.end(), [](const ConformanceCase& c) { return c.case_id == "1617"; });
  ASSERT_NE(it, cases.end());
  const Outcome out = run_conformance_case(*it);
  EXPECT_EQ(out.status, Status::kFeasible);
  const Vec3 rvo2(0.406098276, 0.250415921, 0.0439175814);
  EXPECT_LE((out.new_velocity_mps - rvo2).norm(), 1e-6);  // RVO2-3D's float answer
  EXPECT_NEAR((out.new_velocity_mps - it->agent.preferred_velocity_mps).norm(), 0.49, 0.005);
  const auto exact =
      exact::exact_projection(independent_planes(*it).hs, it->agent.max_speed_mps, it->agent.preferred_velocity_mps);
  ASSERT_TRUE(exact.has_value());
  EXPECT_LE((out.new_velocity_mps - *exact).norm(), kExactTol);
}

TEST(OrcaConformance, GivenCsvWithMissingColumnWhenReadThenErrorNamesLineAndColumn) {
  std::istringstream in("case_id,time_step\n7,0.1\n");
  try {
    read_conformance_csv(in);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("missing column"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace orcamesh::orca
