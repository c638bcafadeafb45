#include "orcamesh/orca/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace orcamesh::orca {

Simulation::Simulation(SolverParams params) : solver_(params) {}

std::size_t Simulation::add_agent(const SimAgent& agent) {
  agents_.push_back(agent);
  return agents_.size() - 1;
}

void Simulation::build_index() {
  positions_.resize(agents_.size());
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    positions_[i] = agents_[i].position_m;
  }
  index_.build(positions_);
}

void Simulation::neighbors_of(std::size_t i, std::vector<NeighborHit>& out) const {
  const SimAgent& a = agents_[i];
  index_.k_nearest(a.position_m, a.max_neighbors, a.neighbor_dist_m * a.neighbor_dist_m, i, out);
}

void Simulation::compute(std::size_t i, Outcome& out) {
  neighbors_of(i, hits_);
  const SimAgent& a = agents_[i];
  neighbors_.clear();
  for (const NeighborHit& h : hits_) {
    const SimAgent& b = agents_[h.index];
    Neighbor nb;
    nb.p_rel_m = b.position_m - a.position_m;
    nb.v_rel_mps = b.velocity_mps - a.velocity_mps;
    nb.shape = b.shape;
    nb.id = h.index;
    neighbors_.push_back(nb);
  }
  AgentState self;
  self.velocity_mps = a.velocity_mps;
  self.preferred_velocity_mps = a.preferred_velocity_mps;
  self.shape = a.shape;
  self.max_speed_mps = a.max_speed_mps;
  self.time_horizon_s = a.time_horizon_s;
  solver_.compute(self, neighbors_, out);
}

double Simulation::step() {
  build_index();
  new_velocities_.resize(agents_.size());
  double min_dist_sq = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    compute(i, outcome_);
    if (!hits_.empty()) {
      min_dist_sq = std::min(min_dist_sq, hits_.front().dist_sq_m2);
    }
    new_velocities_[i] = outcome_.new_velocity_mps;
  }
  const double dt = solver_.params().time_step_s;
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    agents_[i].velocity_mps = new_velocities_[i];
    agents_[i].position_m += new_velocities_[i] * dt;
  }
  return std::sqrt(min_dist_sq);
}

Simulation SphereScenario::make(std::vector<Vec3>& goals) const {
  SolverParams params;
  params.time_step_s = kTimeStep;
  Simulation sim(params);
  const double sphere_r = 100.0 * std::sqrt(static_cast<double>(agents) / 812.0);
  goals.clear();
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < agents; ++i) {
    // Fibonacci lattice: z evenly spaced in (-1, 1), longitude advancing by the golden angle.
    const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(agents);
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double lon = golden * static_cast<double>(i);
    SimAgent a;
    a.position_m = sphere_r * Vec3(rho * std::cos(lon), rho * std::sin(lon), z);
    a.shape = {kRadius, kRadius};
    a.max_speed_mps = 2.0;
    a.time_horizon_s = 10.0;
    a.neighbor_dist_m = 15.0;
    a.max_neighbors = 10;
    goals.push_back(-a.position_m);
    sim.add_agent(a);
  }
  set_preferred(sim, goals);
  return sim;
}

void SphereScenario::set_preferred(Simulation& sim, const std::vector<Vec3>& goals) {
  auto& agents = sim.agents();
  for (std::size_t i = 0; i < agents.size(); ++i) {
    Vec3 to_goal = goals[i] - agents[i].position_m;
    const double d = to_goal.norm();
    if (d > kPreferredSpeed) {
      to_goal *= kPreferredSpeed / d;
    }
    agents[i].preferred_velocity_mps = to_goal;
  }
}

bool SphereScenario::all_arrived(const Simulation& sim, const std::vector<Vec3>& goals) {
  const auto& agents = sim.agents();
  for (std::size_t i = 0; i < agents.size(); ++i) {
    if ((goals[i] - agents[i].position_m).squaredNorm() > kRadius * kRadius) {
      return false;
    }
  }
  return true;
}

}  // namespace orcamesh::orca
