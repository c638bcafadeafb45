// orca_sphere --agents N: the Sphere scenario (see orcamesh/orca/simulation.hpp). Prints
//   steps: <steps until every agent is within one radius of its antipode>
//   min_separation: <smallest centre distance seen at the start of any step, m; 2·radius = 3>
//   median_step_ms: <median wall time of one whole step, ms>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <vector>

#include <CLI/CLI.hpp>

#include "orcamesh/orca/simulation.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ORCA Sphere scenario: N agents on a sphere fly to their antipodes."};
  std::size_t agents = 812;
  std::size_t max_steps = 100000;
  app.add_option("--agents,-n", agents, "number of agents (default 812)")->check(CLI::Range(2, 1000000));
  app.add_option("--max-steps", max_steps, "stop after this many steps even if not arrived (default 100000)")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  using orcamesh::orca::SphereScenario;
  SphereScenario scenario;
  scenario.agents = agents;
  std::vector<orcamesh::geometry::Vec3> goals;
  orcamesh::orca::Simulation sim = scenario.make(goals);

  std::vector<double> step_ms;
  double min_sep = std::numeric_limits<double>::infinity();
  std::size_t steps = 0;
  bool arrived = SphereScenario::all_arrived(sim, goals);
  while (!arrived && steps < max_steps) {
    SphereScenario::set_preferred(sim, goals);
    const auto t0 = std::chrono::steady_clock::now();
    const double sep = sim.step();
    const auto t1 = std::chrono::steady_clock::now();
    step_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    min_sep = std::min(min_sep, sep);
    ++steps;
    arrived = SphereScenario::all_arrived(sim, goals);
  }
  // The final configuration counts too.
  sim.build_index();
  std::vector<orcamesh::orca::NeighborHit> hits;
  for (std::size_t i = 0; i < sim.agents().size(); ++i) {
    sim.neighbors_of(i, hits);
    if (!hits.empty()) {
      min_sep = std::min(min_sep, std::sqrt(hits.front().dist_sq_m2));
    }
  }
  double median = 0.0;
  if (!step_ms.empty()) {
    auto mid = step_ms.begin() + static_cast<std::ptrdiff_t>(step_ms.size() / 2);
    std::nth_element(step_ms.begin(), mid, step_ms.end());
    median = *mid;
  }
  std::printf("steps: %zu\n", steps);
  std::printf("min_separation: %.6f\n", min_sep);
  std::printf("median_step_ms: %.4f\n", median);
  if (!arrived) {
    std::fprintf(stderr, "orca_sphere: not every agent arrived within %zu steps\n", max_steps);
    return 1;
  }
  return 0;
}
