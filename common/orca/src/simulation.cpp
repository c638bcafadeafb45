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
  const std::size_t n = agents_.size();
  if (positions_.size() == n && warm_kth_m_.size() == n) {
    double max_sq = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      max_sq = std::max(max_sq, (agents_[i].position_m - positions_[i]).squaredNorm());
    }
    displacement_sum_m_ += std::sqrt(max_sq);
  } else {
    // Agents were added: no earlier search says anything.
    warm_kth_m_.assign(n, std::numeric_limits<double>::infinity());
    warm_at_m_.assign(n, 0.0);
    candidates_.assign(n, {});
    candidates_at_m_.assign(n, std::numeric_limits<double>::quiet_NaN());
    displacement_sum_m_ = 0.0;
  }
  positions_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    positions_[i] = agents_[i].position_m;
  }
  index_.build(positions_);
}

void Simulation::neighbors_of(std::size_t i, std::vector<NeighborHit>& out) {
  const SimAgent& a = agents_[i];
  const std::size_t k = a.max_neighbors;
  const double range_sq = a.neighbor_dist_m * a.neighbor_dist_m;
  const Vec3& p = positions_[i];
  out.clear();
  if (k == 0) {
    return;
  }
  auto remember = [&]() {
    warm_kth_m_[i] = out.size() == k ? std::sqrt(out.back().dist_sq_m2) : std::numeric_limits<double>::infinity();
    warm_at_m_[i] = displacement_sum_m_;
  };

  // Sparse shortcut: scan the complete list made within range + skin.
  const double skin = 0.2 * a.neighbor_dist_m;
  if (2.0 * (displacement_sum_m_ - candidates_at_m_[i]) <= skin) {  // false for NaN
    for (const std::size_t j : candidates_[i]) {
      const NeighborHit hit{(positions_[j] - p).squaredNorm(), j};
      if (hit.dist_sq_m2 < range_sq) out.push_back(hit);
    }
    std::sort(out.begin(), out.end(), [](const NeighborHit& x, const NeighborHit& y) {
      return x.dist_sq_m2 < y.dist_sq_m2 || (x.dist_sq_m2 == y.dist_sq_m2 && x.index < y.index);
    });
    if (out.size() > k) out.resize(k);
    remember();
    return;
  }

  // Dense shortcut: the bound from the previous query.
  const double bound = warm_kth_m_[i] + 2.0 * (displacement_sum_m_ - warm_at_m_[i]);
  if (bound * bound < range_sq) {
    index_.k_nearest(p, k, bound * bound, i, out);
    if (out.size() == k) {
      remember();
      return;
    }
  }

  // Full search, over range + skin with room for 3k: when fewer than 3k turn up, the list is
  // complete and serves the following steps.
  const std::size_t cap = 3 * k;
  const double wide = a.neighbor_dist_m + skin;
  index_.k_nearest(p, cap, wide * wide, i, search_);
  if (search_.size() < cap) {
    candidates_[i].clear();
    for (const NeighborHit& h : search_) candidates_[i].push_back(h.index);
    candidates_at_m_[i] = displacement_sum_m_;
    out.clear();  // the bounded search above may have left fewer than k
    for (const NeighborHit& h : search_) {
      if (h.dist_sq_m2 < range_sq && out.size() < k) out.push_back(h);
    }
  } else {
    candidates_at_m_[i] = std::numeric_limits<double>::quiet_NaN();
    index_.k_nearest(p, k, range_sq, i, out);
  }
  remember();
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
