#pragma once
// Many ORCA agents with absolute states, stepped together (the Sphere scenario, the
// conformance tool, benchmarks). Every agent treats every other as reciprocal (share 0.5).

#include <cstddef>
#include <vector>

#include "orcamesh/orca/neighbors.hpp"
#include "orcamesh/orca/orca.hpp"

namespace orcamesh::orca {

struct SimAgent {
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
  Vec3 preferred_velocity_mps = Vec3::Zero();
  Ellipsoid shape{0.5, 0.5};
  double max_speed_mps = 1.0;
  double time_horizon_s = 3.0;
  double neighbor_dist_m = 10.0;  ///< only centres closer than this are neighbours (strict)
  std::size_t max_neighbors = 10;  ///< the k nearest of those
};

class Simulation {
 public:
  explicit Simulation(SolverParams params = {});

  std::size_t add_agent(const SimAgent& agent);
  std::vector<SimAgent>& agents() { return agents_; }
  const std::vector<SimAgent>& agents() const { return agents_; }
  const Solver& solver() const { return solver_; }

  /// Rebuilds the neighbour index from the current positions.
  void build_index();
  /// Neighbours of agent i from the last build_index(), nearest first: the max_neighbors
  /// nearest whose centre distance is below neighbor_dist_m (positions as indexed). Exact.
  /// Two shortcuts keep it cheap and never change the answer (D = the sum over rebuilds of the
  /// largest displacement of any agent, so no pair's distance changed by more than 2·ΔD):
  ///  - sparse: when i's last full search found every agent within range + skin (skin =
  ///    0.2·range), and 2·ΔD <= skin since, every agent now in range is on that list, which is
  ///    scanned instead of the tree;
  ///  - dense: the k agents nearest at i's last query are within (k-th distance + 2·ΔD), so the
  ///    tree is searched within that bound first; a bounded search that finds k is exact, and
  ///    one that finds fewer falls back to the full range.
  void neighbors_of(std::size_t i, std::vector<NeighborHit>& out);
  /// Agent i's ORCA outcome from the last build_index() and the current velocities.
  void compute(std::size_t i, Outcome& out);

  /// One step: index, every agent's new velocity, then v <- v_new, p <- p + v dt.
  /// Returns the smallest centre distance among neighbour pairs found at the start of the step
  /// (+inf when no agent has a neighbour).
  double step();

 private:
  Solver solver_;
  std::vector<SimAgent> agents_;
  NeighborIndex index_;
  std::vector<Vec3> positions_;       // at the last build_index()
  std::vector<double> warm_kth_m_;    // per agent: k-th neighbour distance at its last query, or +inf
  std::vector<double> warm_at_m_;     // per agent: displacement_sum_m_ at that query
  std::vector<std::vector<std::size_t>> candidates_;  // per agent: complete list within range + skin
  std::vector<double> candidates_at_m_;  // displacement_sum_m_ when made; NaN when none
  double displacement_sum_m_ = 0.0;   // sum over rebuilds of the largest displacement
  std::vector<NeighborHit> search_;
  std::vector<Vec3> new_velocities_;
  std::vector<NeighborHit> hits_;
  std::vector<Neighbor> neighbors_;
  Outcome outcome_;
};

/// The Sphere scenario of RVO2-3D: n agents spread evenly (Fibonacci lattice) on a sphere of
/// radius 100·sqrt(n/812) m, each flying to its antipode; preferred speed 1 m/s, max speed
/// 2 m/s, radius 1.5 m, time horizon 10 s, time step 0.125 s, 10 neighbours within 15 m.
struct SphereScenario {
  std::size_t agents = 812;
  static constexpr double kRadius = 1.5;
  static constexpr double kPreferredSpeed = 1.0;
  static constexpr double kTimeStep = 0.125;
  /// Builds the simulation and the goals (antipodes).
  Simulation make(std::vector<Vec3>& goals) const;
  /// Sets each agent's preferred velocity towards its goal (length min(1, distance) m/s).
  static void set_preferred(Simulation& sim, const std::vector<Vec3>& goals);
  /// True when every agent is within one radius of its goal.
  static bool all_arrived(const Simulation& sim, const std::vector<Vec3>& goals);
};

}  // namespace orcamesh::orca
