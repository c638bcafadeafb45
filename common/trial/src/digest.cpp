#include "orcamesh/trial/digest.hpp"

#include <algorithm>

namespace orcamesh::trial {

std::pair<std::string, std::string> noncooperative_pair(const ExperimentSpec& spec) {
  std::string coop, other;
  for (const world::DroneSpec& d : spec.scenario.drones) {
    if (d.cooperative && coop.empty()) {
      coop = d.name;
    } else if (other.empty()) {
      other = d.name;
    }
  }
  return {coop, other};
}

double median_control_period(const scoring::DroneRecord& d) {
  std::vector<double> dt;
  for (std::size_t k = 1; k < d.commands.size(); ++k) dt.push_back(d.commands[k].stamp_s - d.commands[k - 1].stamp_s);
  if (dt.empty()) return 0.0;
  std::nth_element(dt.begin(), dt.begin() + static_cast<long>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

PilotCost pilot_cost(const scoring::DroneRecord& d) {
  constexpr double kMoving_mps = 0.05, kMaxHold_s = 0.2;
  PilotCost c;
  c.drone = d.name;
  scoring::Vec3 off = scoring::Vec3::Zero();
  for (std::size_t k = 0; k + 1 < d.commands.size(); ++k) {
    const scoring::CommandSample& s = d.commands[k];
    const double speed = s.v_preferred_mps.norm();
    const double dt = std::min(d.commands[k + 1].stamp_s - s.stamp_s, kMaxHold_s);
    if (!(speed > kMoving_mps) || !(dt > 0.0) || !s.v_command_mps.allFinite()) continue;
    const scoring::Vec3 u = s.v_preferred_mps / speed;
    const double along = s.v_command_mps.dot(u);
    c.time_lost_s += (1.0 - along / speed) * dt;
    off += (s.v_command_mps - along * u) * dt;
    c.detour_m = std::max(c.detour_m, off.norm());
  }
  return c;
}

TrialDigest digest_trial(const ExperimentSpec& spec, const TrialResult& t) {
  TrialDigest g;
  g.error = scoring::score_estimate_error({t.record}, spec.error_bins);
  g.error.bins.clear();
  for (const scoring::DroneRecord& d : t.record.drones) {
    if (!d.commands.empty()) g.pilot_costs.push_back(pilot_cost(d));
  }
  if (spec.kind != ExperimentKind::NonCooperative) return g;
  const auto [coop, other] = noncooperative_pair(spec);
  if (coop.empty() || other.empty()) return g;
  const scoring::DroneRecord& d = t.record.drone(coop);
  g.convergence_fit = scoring::fit_halving(scoring::correction_magnitudes(d, other), 0.02);
  g.control_period_s = median_control_period(d);
  for (const scoring::Correction& c : d.corrections) {
    if (c.target != other) continue;
    // The command sample at the same stamp (decisions are recorded together).
    double corr = 0.0;
    const auto it = std::lower_bound(d.commands.begin(), d.commands.end(), c.stamp_s,
                                     [](const scoring::CommandSample& s, double x) { return s.stamp_s < x; });
    if (it != d.commands.end() && it->stamp_s == c.stamp_s) corr = (it->v_command_mps - it->v_preferred_mps).norm();
    g.convergence.push_back({c.stamp_s, c.u_mps.norm(), c.in_velocity_obstacle, corr});
  }
  return g;
}

}  // namespace orcamesh::trial
