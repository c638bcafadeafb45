// Conformance with the public reference RVO2-3D on 400 seeded random cases (test/data).
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "orcamesh/orca/conformance.hpp"

namespace orcamesh::orca {
namespace {

std::vector<ConformanceCase> load_cases() {
  std::ifstream in(std::string(ORCA_TEST_DATA_DIR) + "/rvo2_3d_cases.csv");
  EXPECT_TRUE(in.good());
  return read_conformance_csv(in);
}

double col(const ConformanceCase& c, const std::string& name) { return std::stod(c.columns.at(name)); }

TEST(OrcaConformance, GivenReferenceCasesWhenFeasibleThenVelocityMatchesRvo2Within1e4TimesMaxSpeed) {
  const auto cases = load_cases();
  ASSERT_EQ(cases.size(), 400u);
  int feasible = 0;
  for (const ConformanceCase& c : cases) {
    if (col(c, "ref_feasible") != 1.0) continue;
    ++feasible;
    const Outcome out = run_conformance_case(c);
    ASSERT_NE(out.status, Status::kRefused) << c.case_id << ": " << out.refusal_reason;
    EXPECT_EQ(out.constraints.size(), static_cast<std::size_t>(col(c, "ref_n_planes"))) << "case " << c.case_id;
    EXPECT_TRUE(out.feasible) << "case " << c.case_id;
    const Vec3 ref(col(c, "ref_new_vx"), col(c, "ref_new_vy"), col(c, "ref_new_vz"));
    const double tol = 1e-4 * std::max(1.0, c.agent.max_speed_mps);
    EXPECT_LE((out.new_velocity_mps - ref).norm(), tol) << "case " << c.case_id;
  }
  EXPECT_GE(feasible, 100);  // the data set must exercise both outcomes
}

TEST(OrcaConformance, GivenReferenceCasesWhenInfeasibleThenLargestViolationMatchesRvo2Within1e4) {
  const auto cases = load_cases();
  int infeasible = 0;
  for (const ConformanceCase& c : cases) {
    if (col(c, "ref_feasible") != 0.0) continue;
    ++infeasible;
    const Outcome out = run_conformance_case(c);
    ASSERT_NE(out.status, Status::kRefused) << c.case_id << ": " << out.refusal_reason;
    EXPECT_FALSE(out.feasible) << "case " << c.case_id;
    EXPECT_NEAR(out.largest_violation_mps, col(c, "ref_max_violation"), 1e-4) << "case " << c.case_id;
    EXPECT_LE(out.new_velocity_mps.norm(), c.agent.max_speed_mps * (1.0 + 1e-12)) << "case " << c.case_id;
  }
  EXPECT_GE(infeasible, 100);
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
