// k-d tree neighbour search against brute force.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "orcamesh/orca/neighbors.hpp"
#include "orcamesh/orca/simulation.hpp"

namespace orcamesh::orca {
namespace {

using geometry::Vec3;

std::vector<NeighborHit> brute(const std::vector<Vec3>& pts, const Vec3& q, std::size_t k, double range_sq,
                               std::size_t exclude) {
  std::vector<NeighborHit> all;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double d = (pts[i] - q).squaredNorm();
    if (i != exclude && d < range_sq) all.push_back({d, i});
  }
  std::sort(all.begin(), all.end(), [](const NeighborHit& a, const NeighborHit& b) {
    return a.dist_sq_m2 < b.dist_sq_m2 || (a.dist_sq_m2 == b.dist_sq_m2 && a.index < b.index);
  });
  if (all.size() > k) all.resize(k);
  return all;
}

TEST(NeighborIndex, GivenRandomPointsWhenQueriedThenEqualsBruteForceKNearestWithinRange) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (std::size_t n : {1u, 2u, 9u, 100u, 1000u}) {
    std::vector<Vec3> pts(n);
    for (auto& p : pts) p = Vec3(u(rng), u(rng), 0.2 * u(rng));
    NeighborIndex index;
    index.build(pts);
    ASSERT_EQ(index.size(), n);
    std::vector<NeighborHit> hits;
    for (int q = 0; q < 100; ++q) {
      const std::size_t self = static_cast<std::size_t>(q) % n;
      const std::size_t k = 1 + static_cast<std::size_t>(q) % 12;
      const double range = 5.0 + static_cast<double>(q % 5) * 10.0;
      index.k_nearest(pts[self], k, range * range, self, hits);
      const auto expected = brute(pts, pts[self], k, range * range, self);
      ASSERT_EQ(hits.size(), expected.size()) << "n=" << n << " q=" << q;
      for (std::size_t i = 0; i < hits.size(); ++i) {
        EXPECT_EQ(hits[i].index, expected[i].index);
        EXPECT_DOUBLE_EQ(hits[i].dist_sq_m2, expected[i].dist_sq_m2);
      }
    }
  }
}

TEST(NeighborIndex, GivenCoincidentPointsWhenQueriedThenTiesBreakByLowerIndex) {
  std::vector<Vec3> pts(20, Vec3(1.0, 2.0, 3.0));
  NeighborIndex index;
  index.build(pts);
  std::vector<NeighborHit> hits;
  index.k_nearest(Vec3(1.0, 2.0, 3.0), 3, 1.0, 0, hits);
  ASSERT_EQ(hits.size(), 3u);
  EXPECT_EQ(hits[0].index, 1u);
  EXPECT_EQ(hits[1].index, 2u);
  EXPECT_EQ(hits[2].index, 3u);
}

TEST(NeighborIndex, GivenRangeWhenPointExactlyAtRangeThenExcluded) {
  std::vector<Vec3> pts{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 0, 0)};
  NeighborIndex index;
  index.build(pts);
  std::vector<NeighborHit> hits;
  index.k_nearest(Vec3(0, 0, 0), 10, 4.0, 0, hits);  // distance 2 == range: excluded (strict)
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(hits[0].index, 2u);
}

}  // namespace
}  // namespace orcamesh::orca

namespace orcamesh::orca {
namespace {

using geometry::Vec3;

// The simulation's shortcuts (candidate lists, warm bounds) must give exactly the brute-force
// k nearest within range, also when agents move (steps) or jump (teleported between steps).
TEST(SimulationNeighbors, GivenMovingAndJumpingAgentsWhenQueriedEachStepThenEqualBruteForce) {
  SphereScenario sc;
  sc.agents = 150;
  std::vector<Vec3> goals;
  Simulation sim = sc.make(goals);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<NeighborHit> hits;
  int compared = 0;
  for (int step = 0; step < 700; ++step) {
    if (step % 37 == 0) {  // a jump no step would make
      auto& a = sim.agents()[static_cast<std::size_t>(step) % sim.agents().size()];
      a.position_m += Vec3(10 * u(rng), 10 * u(rng), 10 * u(rng));
    }
    sim.build_index();
    const auto& agents = sim.agents();
    for (std::size_t i = 0; i < agents.size(); i += (step % 10 == 0 ? 1 : 7)) {
      sim.neighbors_of(i, hits);
      std::vector<NeighborHit> expected;
      for (std::size_t j = 0; j < agents.size(); ++j) {
        const double d = (agents[j].position_m - agents[i].position_m).squaredNorm();
        if (j != i && d < agents[i].neighbor_dist_m * agents[i].neighbor_dist_m) expected.push_back({d, j});
      }
      std::sort(expected.begin(), expected.end(), [](const NeighborHit& a, const NeighborHit& b) {
        return a.dist_sq_m2 < b.dist_sq_m2 || (a.dist_sq_m2 == b.dist_sq_m2 && a.index < b.index);
      });
      if (expected.size() > agents[i].max_neighbors) expected.resize(agents[i].max_neighbors);
      ASSERT_EQ(hits.size(), expected.size()) << "step " << step << " agent " << i;
      for (std::size_t m = 0; m < hits.size(); ++m) {
        ASSERT_EQ(hits[m].index, expected[m].index) << "step " << step << " agent " << i << " m " << m << " d "
                                                     << hits[m].dist_sq_m2 << " vs " << expected[m].dist_sq_m2;
      }
      ++compared;
    }
    SphereScenario::set_preferred(sim, goals);
    sim.step();
  }
  EXPECT_GT(compared, 10000);
}

}  // namespace
}  // namespace orcamesh::orca
