// Benchmarks: one agent's new velocity with 1, 5, 10 neighbours; one whole Sphere step.
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "orcamesh/orca/simulation.hpp"

namespace {

using orcamesh::orca::AgentState;
using orcamesh::orca::Neighbor;
using orcamesh::orca::Outcome;
using orcamesh::orca::Solver;
using orcamesh::orca::Vec3;

// Seeded random neighbourhoods around a sphere agent (radius 1.5, as in the Sphere scenario);
// a pool is cycled through so that branch prediction does not learn one case.
void BM_NewVelocity(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr std::size_t kPool = 256;
  std::vector<AgentState> selves(kPool);
  std::vector<std::vector<Neighbor>> pools(kPool);
  for (std::size_t k = 0; k < kPool; ++k) {
    AgentState& a = selves[k];
    a.shape = {1.5, 1.5};
    a.max_speed_mps = 2.0;
    a.time_horizon_s = 10.0;
    a.velocity_mps = Vec3(u(rng), u(rng), u(rng));
    a.preferred_velocity_mps = Vec3(u(rng), u(rng), u(rng)).normalized();
    for (std::size_t j = 0; j < n; ++j) {
      Neighbor nb;
      Vec3 p;
      do {
        p = 15.0 * Vec3(u(rng), u(rng), u(rng));
      } while (p.norm() < 3.2 || p.norm() > 15.0);
      nb.p_rel_m = p;
      nb.v_rel_mps = 2.0 * Vec3(u(rng), u(rng), u(rng));
      nb.shape = {1.5, 1.5};
      pools[k].push_back(nb);
    }
  }
  const Solver solver(orcamesh::orca::SolverParams{0.125, 1e-9});
  Outcome out;
  std::size_t k = 0;
  for (auto _ : state) {
    solver.compute(selves[k], pools[k], out);
    benchmark::DoNotOptimize(out.new_velocity_mps);
    k = (k + 1) % kPool;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_NewVelocity)->Arg(1)->Arg(5)->Arg(10);

// One whole step (index build, every agent, update) of the Sphere scenario, measured after
// 800 warm-up steps (about 100 s in, when the agents crowd towards the centre).
void BM_SphereStep(benchmark::State& state) {
  orcamesh::orca::SphereScenario sc;
  sc.agents = static_cast<std::size_t>(state.range(0));
  std::vector<Vec3> goals;
  orcamesh::orca::Simulation sim = sc.make(goals);
  for (int k = 0; k < state.range(1); ++k) {
    orcamesh::orca::SphereScenario::set_preferred(sim, goals);
    sim.step();
  }
  for (auto _ : state) {
    orcamesh::orca::SphereScenario::set_preferred(sim, goals);
    benchmark::DoNotOptimize(sim.step());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));  // agent-steps
}
BENCHMARK(BM_SphereStep)->Args({812, 0})->Args({812, 800})->Args({5000, 0})->Unit(benchmark::kMillisecond);

}  // namespace
